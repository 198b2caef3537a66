"""The VI document: model, `.lpvi` files, subsystem flattening and validation."""
from engines.diagram.errors import DiagramError
from engines.diagram.flatten import flatten, resolve_subsystem, subsystem_ports
from engines.diagram.model import VI, Block, Diagram, Endpoint, Panel, PanelItem, Wire
from engines.diagram.validate import Analysis, Node, analyse, validate
from engines.diagram.vifile import FORMAT, VERSION, VIFormatError, dumps, from_json, load, loads, save, to_json

__all__ = ["DiagramError", "flatten", "resolve_subsystem", "subsystem_ports", "VI", "Block", "Diagram", "Endpoint",
           "Panel", "PanelItem", "Wire", "Analysis", "Node", "analyse", "validate", "FORMAT", "VERSION", "VIFormatError",
           "dumps", "from_json", "load", "loads", "save", "to_json"]
