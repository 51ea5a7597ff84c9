"""Certification gust-load envelopes: every gust case of a flight point at once.

`flexloads.envelope.engine.run_gust_batch` advances a batch of 1-cosine gust cases about
one trim and linearization together (exact zero-order hold, one matrix–matrix product per
time step for the whole batch) and keeps only the running extremes of every output, the
station loads included (docs/envelope.md).
"""
