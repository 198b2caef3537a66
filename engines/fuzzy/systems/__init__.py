"""The built-in fuzzy systems as MATLAB `.fis` files (package data; see engines.fuzzy.builtin)."""
