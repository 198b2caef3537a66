"""The FACTS benches' front panels: kit displays, MCB handles, meters, the single-line diagram and the scope."""
