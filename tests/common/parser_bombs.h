#pragma once
// Hostile parser inputs of issue #14 (defects 2 and 6), generated: YAML alias
// bombs and deep YAML nesting in every form yaml-cpp recurses on. The same
// shapes are seeds of tests/fuzz/corpus/yaml (tests/fuzz/corpus/gen_seeds.py).

#include <string>

namespace automoma::testing {

/// "Billion laughs": `levels` anchored lists of `width` aliases to the one
/// before, `width`^`levels` nodes once expanded (9 x 9: 486 bytes, 387 M nodes).
inline std::string YamlAliasBomb(int levels = 9, int width = 9) {
  std::string text = "l0: &l0 [lol";
  for (int j = 1; j < width; ++j) text += ", lol";
  text += "]\n";
  for (int i = 1; i < levels; ++i) {
    const std::string name = std::to_string(i), prev = std::to_string(i - 1);
    text.append("l").append(name).append(": &l").append(name).append(" [*l").append(prev);
    for (int j = 1; j < width; ++j) text.append(", *l").append(prev);
    text += "]\n";
  }
  return text;
}

enum class YamlNesting { kFlowList, kFlowMap, kBlockList, kBlockMap };

/// A document whose collections nest `depth` deep.
inline std::string DeepYaml(YamlNesting shape, int depth) {
  std::string text;
  switch (shape) {
    case YamlNesting::kFlowList:  // [[[...]]]
      return std::string(depth, '[') + std::string(depth, ']');
    case YamlNesting::kFlowMap:  // {a: {a: ... 1}}
      for (int i = 0; i < depth; ++i) text += "{a: ";
      return text + "1" + std::string(depth, '}');
    case YamlNesting::kBlockList:  // - - - ... 1
      for (int i = 0; i < depth; ++i) text += "- ";
      return text + "1\n";
    case YamlNesting::kBlockMap:  // a:\n a:\n  a: ...
      for (int i = 0; i < depth - 1; ++i) text += std::string(i, ' ') + "a:\n";
      return text + std::string(depth - 1, ' ') + "a: 1\n";
  }
  return text;
}

}  // namespace automoma::testing
