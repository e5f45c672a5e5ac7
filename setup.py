"""Packaging glue that pyproject.toml cannot express: ship ``msgs_config/`` (the default
ROS params files, kept at the top of the repository where the README and ``--config``
point) inside the package as ``fishtail_twin/msgs_config/``, so that a regular (non
editable) install has its defaults. ``fishtail_twin.config.default_config_dir`` finds
them in either place. Everything else is in pyproject.toml."""

from setuptools import find_packages, setup

setup(
    packages=[*find_packages(include=["fishtail_twin*"]), "fishtail_twin.msgs_config"],
    package_dir={"fishtail_twin.msgs_config": "msgs_config"},
)
