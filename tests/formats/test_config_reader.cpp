// The one config reader (formats/config_reader.hpp): --set merged into a document, and the
// reader's errors naming file, key and reason.
#include <gtest/gtest.h>

#include <phri/formats/config_reader.hpp>
#include <phri/formats/yaml_read.hpp>

#include "test_support.hpp"

namespace phri {
namespace {

using test::errorOf;

YAML::Node merged(const std::string& yaml, const std::vector<std::string>& overrides) {
  YAML::Node root = YAML::Load(yaml);
  for (const auto& o : overrides) applyOverride(root, o);
  return root;
}

TEST(ConfigOverride, MergesDottedKeysAsYamlValues) {
  const YAML::Node root = merged("a: 1\nb: {c: 2, d: [1, 2]}\nlist: [{x: 1}, {x: 2}]\n",
                                 {"a=5", "b.c=hello", "b.d=[3, 4, 5]", "e.f.g=true", "list.1.x=7", "b.url=udpm://h:7667?ttl=0"});
  EXPECT_EQ(root["a"].as<int>(), 5);
  EXPECT_EQ(root["b"]["c"].as<std::string>(), "hello");
  EXPECT_EQ(root["b"]["d"].size(), 3u);
  EXPECT_EQ(root["b"]["d"][2].as<int>(), 5);
  EXPECT_TRUE(root["e"]["f"]["g"].as<bool>());  // absent sections are created
  EXPECT_EQ(root["list"][1]["x"].as<int>(), 7);
  EXPECT_EQ(root["list"][0]["x"].as<int>(), 1);
  EXPECT_EQ(root["b"]["url"].as<std::string>(), "udpm://h:7667?ttl=0");  // split at the first '='
  EXPECT_TRUE(merged("a: 1\n", {"a="})["a"].IsNull());  // empty: back to the default
}

TEST(ConfigOverride, BadOverridesNameThemselves) {
  for (const auto& [assignment, words] : std::vector<std::pair<std::string, std::string>>{
           {"end_samples", "--set end_samples: expected KEY=VALUE"},
           {"=3", "--set =3: expected KEY=VALUE"},
           {"a..b=1", "--set a..b=1: empty part"},
           {"a.b=1", "--set a.b=1: 'a' is not a section"},
           {"list.5=1", "--set list.5=1: 'list' has no element 5"},
           {"b=[1, 2", "--set b=[1, 2: malformed value"}}) {
    YAML::Node root = YAML::Load("a: 1\nlist: [1, 2]\n");
    const std::string what = errorOf([&, a = assignment] { applyOverride(root, a); });
    EXPECT_EQ(what.rfind(words, 0), 0u) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

// A small struct with a section and a list of sections, read the way every loader reads.
struct Part {
  std::string name;
  double weight = 1.0;
  template <class V>
  void visit(V& v) {
    v("name", name, schema::required());
    v("weight", weight, schema::positive());
  }
};

struct Sample {
  int count = 3;
  double ratio = 0.5;
  bool on = true;
  std::string mode = "fast";
  std::string file;
  Eigen::VectorXd bias;
  std::vector<Part> parts;
  struct Inner {
    double gain = 2.0;
    template <class V>
    void visit(V& v) {
      v("gain", gain, schema::atLeast(1.0));
    }
  } inner;
  template <class V>
  void visit(V& v) {
    using namespace schema;
    v("count", count, atLeast(1));
    v("ratio", ratio, positive() & below(1.0));
    v("on", on);
    v("mode", mode, oneOf({"fast", "slow"}));
    v.path("file", file);
    v("bias", bias, orWord("measure") & size(2));
    v("parts", parts);
    v.section("inner", inner);
    v.require(count > ratio, "count", "must exceed ratio");
  }
};

Sample read(const std::string& path, const std::vector<std::string>& overrides = {}) {
  Sample s;
  readConfig(ConfigDocument::load(path, overrides), s);
  return s;
}

TEST(ConfigReader, ReadsKnownKeysKeepsDefaultsAndResolvesPathsFromTheFile) {
  test::TempDir dir;
  const std::string path = dir.file("s.yaml", "count: 4\nfile: data/x.json\nbias: measure\nparts: [{name: a}, {name: b, weight: 3}]\n");
  const Sample s = read(path);
  EXPECT_EQ(s.count, 4);
  EXPECT_EQ(s.ratio, 0.5);
  EXPECT_EQ(s.mode, "fast");
  EXPECT_EQ(s.inner.gain, 2.0);
  EXPECT_EQ(s.bias.size(), 0);
  EXPECT_EQ(s.file, dir.path("data/x.json"));  // relative to the file
  ASSERT_EQ(s.parts.size(), 2u);
  EXPECT_EQ(s.parts[1].weight, 3.0);
  // A path given by --set is the command line's: relative to the working directory.
  EXPECT_EQ(read(path, {"file=run/x.json"}).file, "run/x.json");
  EXPECT_EQ(read(path, {"inner.gain=4", "bias=[1, 2]"}).inner.gain, 4.0);
  EXPECT_EQ(read(dir.file("empty.yaml", "")).count, 3);  // an empty file: every default
}

TEST(ConfigReader, RejectsUnknownKeysWrongTypesAndRangesWithFileKeyAndReason) {
  test::TempDir dir;
  for (const auto& [yaml, message] : std::vector<std::pair<std::string, std::string>>{
           {"cont: 4\n", "cont: unknown key"},
           {"inner: {gain: 2, gian: 3}\n", "inner.gian: unknown key"},
           {"count: many\n", "count: expected an integer"},
           {"count: 0\n", "count: must be at least 1, got 0"},
           {"ratio: 1\n", "ratio: must be in (0, 1), got 1"},
           {"ratio: .nan\n", "ratio: must be finite"},
           {"on: maybe\n", "on: expected true or false"},
           {"mode: [fast]\n", "mode: expected text, got a list"},
           {"mode: medium\n", "mode: expected one of fast, slow, got 'medium'"},
           {"bias: [1, 2, 3]\n", "bias: expected 2 numbers, got 3"},
           {"bias: guess\n", "bias: expected a list of numbers or 'measure'"},
           {"parts: [{name: a}, {weight: 2}]\n", "parts[1].name: missing key"},
           {"parts: [{name: a, weight: -1}]\n", "parts[0].weight: must be positive, got -1"},
           {"inner: 3\n", "inner: expected a mapping, got a value"},
           {"count: 1\nratio: 0.99\ninner: {gain: 0.5}\n", "inner.gain: must be at least 1, got 0.5"},
           {"- 1\n", "expected a mapping"}}) {
    const std::string path = dir.file("bad.yaml", yaml);
    const std::string what = errorOf([&] { read(path); });
    EXPECT_EQ(what, path + ": " + message) << yaml;
  }
}

TEST(ConfigReader, ErrorsOfAnOverriddenKeyNameTheOverride) {
  test::TempDir dir;
  const std::string path = dir.file("s.yaml", "count: 4\n");
  EXPECT_EQ(errorOf([&] { read(path, {"inner.gian=3"}); }), "--set inner.gian=3: " + path + ": inner.gian: unknown key");
  EXPECT_EQ(errorOf([&] { read(path, {"count=0"}); }), "--set count=0: " + path + ": count: must be at least 1, got 0");
  EXPECT_EQ(errorOf([&] { read(path, {"inner=3"}); }), "--set inner=3: " + path + ": inner: expected a mapping, got a value");
  EXPECT_EQ(errorOf([&] { read(path, {"parts.0.name=x"}); }),
            "--set parts.0.name=x: " + path + ": parts: expected a list, got a mapping");
  // Not the override's key: the error is the file's own.
  EXPECT_EQ(errorOf([&] { read(dir.file("t.yaml", "count: 0\n"), {"ratio=0.2"}); }),
            dir.path("t.yaml") + ": count: must be at least 1, got 0");
}

// ------------------------------------------------------------ the shipped configs

// Found by the fuzzer: a config naming a file whose name is too long for the system made
// std::filesystem throw its own exception, which ended the service instead of a one-line error.
TEST(YamlFile, APathTheSystemCannotLookUpIsBadInputNamingIt) {
  const std::string path = "/tmp/" + std::string(300, 'x') + ".yaml";
  const std::string error = errorOf([&] { loadYamlFile(path); });
  EXPECT_NE(error.find(path), std::string::npos);
  EXPECT_NE(error.find("cannot be looked up"), std::string::npos) << error;
  EXPECT_NE(errorOf([] { loadYamlFile("/tmp/no-such-phri-file.yaml"); }).find("no such file"), std::string::npos);
}

}  // namespace
}  // namespace phri
