"""LabPanel numerics: diagram model, block library, compiler, solvers, controllers, fuzzy inference. No Qt here."""
