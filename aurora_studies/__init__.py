"""Studies of many runs: sweeps, the report with its figures and the paper's claims,
and picking a policy to show. Outside the minimal core: nothing else in aurora_core
imports it."""
