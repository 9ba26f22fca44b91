// Allowed: features sits above robot and formats.
#include <phri/features/feature_set.hpp>
#include <phri/formats/yaml_read.hpp>
#include <phri/robot/robot_model.hpp>
