"""Distinct FMU instances in parallel threads (ctypes releases the GIL in every FMI call, so they do run
at once) give bit for bit what the same instances give one after the other."""

from __future__ import annotations

import threading

import numpy as np
import pytest

from tests.helpers.fmu import VERSIONS, Fmu

THREADS = 8


def run(unpacked, version, k):
    inst = Fmu(unpacked, version).init({"pipe.length": 800.0 + 50.0 * k, "topdrive.mode": 1},
                                       {"topdrive.speed_command": 2.0 + k})
    rows = inst.run(60, 0.01)
    inst.free()
    return rows


@pytest.mark.parametrize("version", VERSIONS)
def test_instances_in_eight_threads_equal_serial_runs_bit_for_bit(unpacked, version):
    serial = [run(unpacked, version, k) for k in range(THREADS)]
    parallel = [None] * THREADS

    def work(k):
        parallel[k] = run(unpacked, version, k)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(THREADS)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k in range(THREADS):
        assert np.array_equal(parallel[k], serial[k]), k
