"""The search over all valid layouts (§3): candidates from generator G or a
catalog, solved in groups over any executor, the best certified-regular one;
or split by generator prefixes (shards.py) over a process pool or a dask cluster (cluster.py)."""
