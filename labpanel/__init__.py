"""LabPanel, a desktop virtual lab bench.

The repository keeps its four layers as top-level folders (app/, widgets/, hardware/, engines/);
setup.py installs them as the subpackages of this one package, so nothing but `labpanel` goes
into site-packages: `labpanel.engines` < `labpanel.hardware` < `labpanel.widgets` < `labpanel.app`.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("labpanel")
except PackageNotFoundError:  # running from a source tree that was never installed
    __version__ = "0+unknown"
