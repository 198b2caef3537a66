"""Qt views of the lab record: the PDF writer."""
