# rfa_sim: filled in by the finite-element work (sim/).
