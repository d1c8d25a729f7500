"""Times scikit-learn KMeans (one thread, n_init=1, k-means++, Lloyd) on the
point sets in a JSON file written by bench/kmeans-vs-sklearn.mjs.

Reads one seed per line on stdin and answers each with one JSON line,
{"ms": …, "inertia": …}, so the caller can alternate its own runs with these
(the two sample the same minutes of a machine whose speed drifts). The first
line it prints is {"sklearn": VERSION}, once the data is loaded."""
import json
import sys
import time

import numpy as np
import sklearn
from sklearn.cluster import KMeans
from threadpoolctl import threadpool_limits

sets = json.load(open(sys.argv[1]))
data = [(np.array(s["points"]).reshape(-1, 3), s["k"]) for s in sets]
print(json.dumps({"sklearn": sklearn.__version__}), flush=True)
with threadpool_limits(1):
    for line in sys.stdin:
        seed = int(line)
        t = time.perf_counter()
        total = 0.0
        for x, k in data:
            total += KMeans(n_clusters=k, n_init=1, random_state=seed, algorithm="lloyd").fit(x).inertia_
        ms = 1000 * (time.perf_counter() - t)
        print(json.dumps({"ms": ms, "inertia": total}), flush=True)
