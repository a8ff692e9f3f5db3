"""The one YAML loader of plans, train configs and reward variants: safe, UTF-8, duplicate keys refused.

PyYAML keeps the last of two equal keys without a word, so a setting pasted twice would quietly win.
It lives in reward_library because that is the lowest package all three loaders import.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml


class YamlFileError(ValueError):
    """A YAML file or value that does not read; the message names the source and line."""


class _DuplicateKey(yaml.constructor.ConstructorError):
    pass


class _StrictLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):  # libyaml's parser where built: 5x faster
    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            seen: dict = {}
            for key_node, _ in node.value:
                if key_node.tag == "tag:yaml.org,2002:merge":  # `<<: *base` may be overridden key by key
                    continue
                key = self.construct_object(key_node, deep=True)
                try:
                    if key in seen:
                        raise _DuplicateKey(None, None, f"duplicate key {key!r} (also on line {seen[key] + 1})",
                                            key_node.start_mark)
                    seen[key] = key_node.start_mark.line
                except TypeError:  # an unhashable key: SafeConstructor refuses it below
                    continue
        return super().construct_mapping(node, deep=deep)


def load_yaml(text: str, source: str) -> Any:
    """Parse YAML text; errors name the source, the line and the problem."""
    try:
        return yaml.load(text, Loader=_StrictLoader)  # noqa: S506  (a SafeLoader subclass)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" line {mark.line + 1}:" if mark else ""
        if isinstance(err, _DuplicateKey):
            raise YamlFileError(f"{source}:{where} {err.problem}") from None
        raise YamlFileError(f"{source}:{where} malformed YAML ({getattr(err, 'problem', None) or err})") from None


def read_yaml(path: Path) -> Any:
    """Read and parse a YAML file; a missing, unreadable or non-UTF-8 file is a YamlFileError."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as err:
        raise YamlFileError(f"{path}: cannot read ({err.strerror or err})") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as err:
        line = raw[:err.start].count(b"\n") + 1
        raise YamlFileError(f"{path}: line {line}: not UTF-8 text (byte {raw[err.start]:#04x})") from None
    return load_yaml(text, str(path))
