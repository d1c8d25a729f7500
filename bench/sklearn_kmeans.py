"""Times scikit-learn KMeans (one thread, n_init=1, k-means++, Lloyd) on the
point sets in a JSON file written by bench/kmeans-vs-sklearn.mjs; prints JSON."""
import json
import sys
import time

import numpy as np
from sklearn.cluster import KMeans
from threadpoolctl import threadpool_limits

sets = json.load(open(sys.argv[1]))
runs = int(sys.argv[2]) if len(sys.argv) > 2 else 5
data = [(np.array(s["points"]).reshape(-1, 3), s["k"]) for s in sets]
times, inertia = [], []
with threadpool_limits(1):
    for seed in range(runs):
        t = time.perf_counter()
        total = 0.0
        for x, k in data:
            total += KMeans(n_clusters=k, n_init=1, random_state=seed, algorithm="lloyd").fit(x).inertia_
        times.append(time.perf_counter() - t)
        inertia.append(total)
import sklearn

print(json.dumps({"sklearn": sklearn.__version__, "times_ms": [1000 * t for t in times], "inertia": inertia}))
