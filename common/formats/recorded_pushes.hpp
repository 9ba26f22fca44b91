#pragma once
/// @file
/// Recorded human pushes in the schema of the authors' pilot data (one JSON file, a list
/// "pushes" of records: plan, u_h, deform_start_index, known, corrected, authors' logged values).
/// The data itself never ships with phri; this reads any file of that schema.

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

namespace phri {

struct RecordedPush {
  int index = 0;                  ///< position in the file's "pushes" list
  std::string run;
  int participant = -1;
  int run_index = -1;             ///< the push's order within its run ("index"), -1 if absent
  double push_time = -1.0;        ///< trajectory time of the push ("t_push"), s; -1 if absent
  Eigen::MatrixXd plan;           ///< ξ_R, waypoints × joints, rad
  Eigen::MatrixXd deformed;       ///< ξ_H as the authors logged it
  Eigen::VectorXd u_h;            ///< N·m, bias removed, Kinova sign
  int window_start = 0;           ///< first deformed waypoint
  std::vector<std::string> known; ///< the robot's hypothesis space, phri feature names
  std::string corrected;          ///< phri feature name, or "accident"
  std::map<std::string, double> authors_delta_phi;  ///< by phri feature name
  std::map<std::string, double> authors_beta;
  std::map<std::string, double> authors_weight;     ///< their solved w_i (relevance weight)
};

struct RecordedPushFile {
  std::vector<RecordedPush> pushes;
  /// One line per record that was skipped: "push 17: <what is wrong>".
  std::vector<std::string> rejected;
};

/// The data's feature names in phri's: "coffee" is the cup-orientation feature.
std::string phriFeatureName(const std::string& recorded_name);

/// Reads and validates a file. The file itself must be JSON with a "pushes" list (else
/// InputError naming it); a malformed or inconsistent record is skipped and reported by index.
/// `dof` is the robot's joint count. Records whose `deformed` differs from
/// plan + μ·H·u_h by more than `consistency_tolerance` are rejected as inconsistent.
RecordedPushFile readRecordedPushes(const std::string& path, int dof, int window, double mu,
                                    double consistency_tolerance = 1e-9);

}  // namespace phri
