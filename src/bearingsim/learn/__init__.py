"""Learning from simulation (issue 14): ``features`` computes the physical features of a signal
(the same way for simulated and measured ones), ``model`` trains a classifier on them and reads
and writes its file (plain JSON, no code executed on loading)."""
