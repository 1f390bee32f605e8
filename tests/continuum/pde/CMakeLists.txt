# tests of the PDE integration (issue 4)
