"""YAML reading shared by both stages' config loaders: floats as YAML 1.2 reads them.

PyYAML follows YAML 1.1, whose implicit floats need a '.': it read ``dt: 1e-5`` as the text
'1e-5', which a schema then refused as "not a number". Every SPH/DEM user writes ``1e-5``;
:func:`yaml_load` reads it as the number it is.
"""
from __future__ import annotations

import re

import yaml


class _Yaml12FloatLoader(yaml.SafeLoader):
    """SafeLoader whose implicit floats include an exponent without a '.' (YAML 1.2)."""


_Yaml12FloatLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float", re.compile(r"^[-+]?[0-9][0-9_]*(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"))


def yaml_load(text):
    """``yaml.safe_load`` that reads ``1e-5`` as a number (YAML 1.2 floats)."""
    return yaml.load(text, Loader=_Yaml12FloatLoader)
