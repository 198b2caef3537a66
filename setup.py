"""Install the four layer folders as one package, `labpanel`.

The folders stay at the top of the repository (app/, widgets/, hardware/, engines/); each is
mapped to `labpanel.<folder>` so that no bare `app` or `engines` lands in site-packages. Every
other setting is in pyproject.toml.
"""

from setuptools import find_packages, setup

LAYERS = ("app", "widgets", "hardware", "engines")

packages = ["labpanel"]
package_dir = {"labpanel": "labpanel"}
for layer in LAYERS:
    package_dir[f"labpanel.{layer}"] = layer
    packages += [f"labpanel.{layer}"] + [f"labpanel.{layer}.{sub}" for sub in find_packages(layer)]

setup(packages=packages, package_dir=package_dir)
