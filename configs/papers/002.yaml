# Paper 002 (Lee et al.): the layered dual-arm assembly, bi-spiral P-phase and async D-phase. What
# `pih reproduce 002` runs.
paper: "002"
title: "Layered peg-in-hole on two torque-controlled arms: the bi-spiral search and the asynchronous D-phase (Lee et al.)"
campaigns: [layered_p_phase, layered_d_phase, layered_full, layered_controller_error]
