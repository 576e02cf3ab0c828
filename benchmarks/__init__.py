"""The speed benchmark (``vpocket-crb benchmark``): the model's cost per step against its floors and a
baseline, the default case end to end, the full study, and the documentation's cost table.

=================== ============================================================
module              holds
=================== ============================================================
suite               the timings, the end-to-end and study runs, the import times, benchmark.json
cost_doc            docs/model.md §10.4's cost table and the figures quoted from benchmark.json
callback_overhead   the floors: the model's bodies alone, with an empty callback, with the crossing
builtin_contact     the baseline: the same bodies with Exudyn's built-in contact, no Python per step
=================== ============================================================
"""
