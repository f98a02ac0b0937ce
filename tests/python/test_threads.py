"""The long calls release the GIL; running them in threads gives exactly what running them in
sequence gives. (How much faster threads are is measured by scripts/python-threads.py.)"""

from concurrent.futures import ThreadPoolExecutor

import numpy as np

import xbsc
from conftest import EXAMPLES


def test_renders_deformations_and_solves_in_threads_match_the_sequential_ones():
    scenes = [xbsc.Scene.load(p) for p in EXAMPLES]
    jobs = [lambda s=s: xbsc.render(s, mode="diffuse", width=160) for s in scenes]
    jobs += [lambda s=s: xbsc.render(s, mode="flat", width=160) for s in scenes]
    jobs.append(lambda: xbsc.deform(scenes[-1], squash=0.7)[0].to_json())
    rgba = np.zeros((50, 60, 4), dtype=np.uint8)
    rgba[::7, ::9] = (200, 100, 50, 255)
    jobs.append(lambda: xbsc.diffuse(rgba)[0])
    sequential = [job() for job in jobs]
    with ThreadPoolExecutor(max_workers=4) as pool:
        threaded = list(pool.map(lambda job: job(), jobs))
    for a, b in zip(sequential, threaded):
        assert np.array_equal(a, b) if isinstance(a, np.ndarray) else a == b
