#!/usr/bin/env python3
"""Writes the parser-limit seeds of issue #14 (defects 2 and 6) into
tests/fuzz/corpus/urdf and tests/fuzz/corpus/yaml (files named limits_*).

The committed seeds are small (< 100 KB): just past each limit, so a fuzzer
mutates around it. `--big` also writes the crash inputs at full size (the
100,000-level URDF of the issue, ~0.9 MB) for a manual run; do not commit them.
The same shapes are generated in C++ by tests/common/parser_bombs.h.
"""
import argparse
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def nested_urdf(levels, one_line=False):
    sep = "" if one_line else "\n"
    return (f'<robot name="deep">{sep}<link name="base">{sep}' + f"<a>{sep}" * levels +
            f"</a>{sep}" * levels + f"</link>{sep}</robot>\n")


def many_attributes_urdf(count):
    attrs = "".join(f' a{i}="1"' for i in range(count))
    return f'<robot name="r">\n<link name="l">\n<a{attrs}/>\n</link>\n</robot>\n'


def chain_urdf(links):
    out = ['<robot name="chain">']
    for i in range(links):
        out.append(f'<link name="l{i}"/>')
        if i == 0:
            continue
        mimic = f'<mimic joint="j{i - 1}"/>' if i > 1 else ""
        out.append(f'<joint name="j{i}" type="revolute"><parent link="l{i - 1}"/>'
                   f'<child link="l{i}"/><limit lower="-1" upper="1" effort="1" velocity="1"/>'
                   f'{mimic}</joint>')
    return "\n".join(out) + "\n</robot>\n"


def alias_bomb(levels=9, width=9):
    lines = ["l0: &l0 [" + ", ".join(["lol"] * width) + "]"]
    for i in range(1, levels):
        lines.append(f"l{i}: &l{i} [" + ", ".join([f"*l{i - 1}"] * width) + "]")
    return "\n".join(lines) + "\n"


def deep_yaml(shape, depth):
    if shape == "flow_list":
        return "[" * depth + "]" * depth + "\n"
    if shape == "flow_map":
        return "{a: " * depth + "1" + "}" * depth + "\n"
    if shape == "block_list":
        return "- " * depth + "1\n"
    if shape == "block_map":
        return "".join(" " * i + "a:\n" for i in range(depth - 1)) + " " * (depth - 1) + "a: 1\n"
    raise ValueError(shape)


def seeds(big):
    out = {
        "urdf/limits_nested_257.urdf": nested_urdf(255),
        "urdf/limits_nested_2000_one_line.urdf": nested_urdf(2000, one_line=True),
        "urdf/limits_attributes_65.urdf": many_attributes_urdf(65),
        "urdf/limits_attributes_2000.urdf": many_attributes_urdf(2000),
        "urdf/limits_chain_300.urdf": chain_urdf(300),
        "yaml/limits_alias_bomb_9x9.yaml": alias_bomb(9, 9),
        "yaml/limits_alias_bomb_3x100.yaml": alias_bomb(3, 100),
        "yaml/limits_alias_cycle.yaml": "a: &self [1, *self]\nb: &m {c: {d: *m}}\n",
        "yaml/limits_aliases_10001.yaml": "a: &a 1\nb: [" + "*a, " * 10001 + "1]\n",
        "yaml/limits_flow_list_1000.yaml": deep_yaml("flow_list", 1000),
        "yaml/limits_flow_map_1000.yaml": deep_yaml("flow_map", 1000),
        "yaml/limits_block_list_1000.yaml": deep_yaml("block_list", 1000),
        "yaml/limits_block_map_100.yaml": deep_yaml("block_map", 100),
    }
    if big:
        out["urdf/limits_nested_100000.urdf"] = nested_urdf(100000)
        out["urdf/limits_nested_30000.urdf"] = nested_urdf(30000)
        out["urdf/limits_chain_20000.urdf"] = chain_urdf(20000)
        out["yaml/limits_flow_list_100000.yaml"] = deep_yaml("flow_list", 100000)
        out["yaml/limits_flow_map_100000.yaml"] = deep_yaml("flow_map", 100000)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--big", action="store_true", help="also the full-size crash inputs")
    parser.add_argument("--out", default=HERE, help="corpus root (default: this folder)")
    args = parser.parse_args()
    for name, text in seeds(args.big).items():
        path = os.path.join(args.out, name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w") as f:
            f.write(text)
        print(f"{path}: {len(text)} bytes")


if __name__ == "__main__":
    main()
