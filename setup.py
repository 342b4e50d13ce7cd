"""The package list for setuptools (the rest of the metadata is in pyproject.toml).

The shipped robots (``config/*.yaml``) and strokes (``poses/*.yaml``) stay in the top-level
directories and ship as the package data of two packages mapped onto them, so that
``importlib.resources`` finds them wherever a wheel is installed (site-packages, ``pip install
--target DIR``); controller/config/assets.py reads them. pyproject.toml cannot combine
``packages.find`` with mapped packages, and listing every package by hand there would let a
new subpackage be left out of the wheel.
"""

from setuptools import find_packages, setup

SHIPPED = {"controller.config.robots": "config", "controller.config.poses": "poses"}

setup(
    packages=[*find_packages(include=["controller*", "twin*", "firmware_bridge*"]), *SHIPPED],
    package_dir=SHIPPED,
)
