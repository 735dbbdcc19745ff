"""Packages for setuptools (the rest of the metadata is in pyproject.toml).

The wheel carries the shipped `configs/` and `campaigns/` as `pih/_project/`, so a non-editable `pip install .`
can run a shipped campaign by name; a checkout (or an editable install) finds them beside the package.
"""

from pathlib import Path

from setuptools import find_packages, setup

SHIPPED = ("configs", "campaigns")

packages = find_packages(include=["pih", "pih.*"])
package_dir = {}
package_data = {}
for folder in SHIPPED:
    for directory in [Path(folder), *sorted(p for p in Path(folder).rglob("*") if p.is_dir())]:
        name = ".".join(("pih", "_project", *directory.parts))
        packages.append(name)
        package_dir[name] = str(directory)
        package_data[name] = ["*.yaml"]

package_data["pih.report"] = ["*.mplstyle", "templates/*"]  # the figure style and the HTML templates

setup(packages=packages, package_dir=package_dir, package_data=package_data)
