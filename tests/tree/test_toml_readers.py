"""Every TOML text the program reads is parsed by config::ParseToml, which bounds its nesting
before toml++ (which recurses once per level) sees it: no other call of toml++'s parser."""

import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[2]
PARSE = re.compile(r"\btoml::(parse|parse_file)\s*\(")
THE_ONE = pathlib.Path("experiments/config/toml_parse.cc")


def parser_calls(root):
    found = []
    for top in ("common", "envs", "agents", "experiments", "python", "bench"):
        for path in sorted((root / top).rglob("*")):
            if path.suffix in (".h", ".cc") and path.relative_to(root) != THE_ONE:
                for n, line in enumerate(path.read_text().splitlines(), 1):
                    if PARSE.search(line):
                        found.append(f"{path.relative_to(root)}:{n}: {line.strip()}")
    return found


def test_every_toml_text_is_parsed_through_the_depth_check():
    assert (ROOT / THE_ONE).exists()
    assert parser_calls(ROOT) == [], "parse TOML with config::ParseToml (toml_parse.h)"


def test_the_check_sees_a_direct_call(tmp_path):
    (tmp_path / "experiments").mkdir()
    (tmp_path / "experiments" / "x.cc").write_text('auto t = toml::parse(text, "x");\n')
    assert parser_calls(tmp_path) == ['experiments/x.cc:1: auto t = toml::parse(text, "x");']
