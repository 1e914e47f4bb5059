"""``vtbt bench tree``: tick cost of vtbt trees against the same trees in bare py_trees.

Prints, from one run:

* CPU per node-tick of an N-node tree, vtbt with the event log on vs bare py_trees, for leaves
  that only return a status and for leaves that read and write one blackboard value per tick
  (py_trees through its blackboard Client, vtbt through ports);
* load + validate time of an N-node YAML file (and the py_trees build time after it);
* what monitoring costs per node-tick at 100 and 3000 leaves (event log on minus off), next to
  py_trees' own SnapshotVisitor.

Every figure is the median of several interleaved repeats of CPU time (``process_time``), so a
busy shared machine shifts both sides alike; compare the ratios.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from typing import Any, Callable

import py_trees
from py_trees.common import Access, ParallelPolicy, Status

from ..bt.loader import Loader, load_tree
from ..bt.monitor import Monitor, attach
from ..bt.ports import Param, Port
from ..bt.registry import register_skill
from ..bt.skill import RunContext, Skill
from ..backends.base import SimClock


@register_skill("bench_counter")
class BenchCounter(Skill):
    """Benchmark leaf: RUNNING for ``period`` ticks, then SUCCESS (optionally one port read+write)."""

    params = {"period": Param("int", 3, "ticks per activation", range=(1, None)),
              "use_ports": Param("bool", False, "read and write one value per tick")}
    inputs = {"x": Port("int", "a counter", default=0)}
    outputs = {"y": Port("int", "counter + 1")}

    def initialise(self) -> None:
        self.n = 0
        self.period = self.p["period"]
        self.ports = self.p["use_ports"]

    def update(self) -> Status:
        if self.ports:
            self.write("y", self.read("x") + 1)
        self.n += 1
        return Status.SUCCESS if self.n >= self.period else Status.RUNNING


class BareCounter(py_trees.behaviour.Behaviour):
    """The same leaf in plain py_trees."""

    def __init__(self, name: str, period: int, use_ports: bool, key_in: str, key_out: str):
        super().__init__(name=name)
        self.period0 = period
        self.ports = use_ports
        if use_ports:
            self.bb = self.attach_blackboard_client(name=name)
            self.bb.register_key(key=key_in, access=Access.READ)
            self.bb.register_key(key=key_out, access=Access.WRITE)
            self.kin, self.kout = key_in, key_out

    def initialise(self) -> None:
        self.n = 0
        self.period = self.period0

    def update(self) -> Status:
        if self.ports:
            self.bb.set(self.kout, self.bb.get(self.kin) + 1)
        self.n += 1
        return Status.SUCCESS if self.n >= self.period else Status.RUNNING


def _shape(nodes: int) -> tuple[int, int]:
    """(groups, leaves per group) so that 1 + groups * (1 + leaves) is about ``nodes``."""
    leaves = 29
    groups = max(1, round((nodes - 1) / (leaves + 1)))
    if nodes < 100:
        groups, leaves = 1, max(1, nodes - 2)
    return groups, leaves


def tree_yaml(nodes: int, use_ports: bool) -> str:
    groups, leaves = _shape(nodes)
    out = ["tree: bench", "blackboard: {x0: 0}", "root:", "  name: all", "  synchronise: false", "  parallel:"]
    for g in range(groups):
        out += [f"    - name: g{g}", "      synchronise: false", "      parallel:"]
        for i in range(leaves):
            extra = ""
            if use_ports:
                extra = ', inputs: {x: "{x0}"}, outputs: {y: "{y%d_%d}"}' % (g, i)
            out.append(f"        - {{skill: bench_counter, name: l{g}_{i}, params: {{period: {3 + i % 5}, "
                       f"use_ports: {str(use_ports).lower()}}}{extra}}}")
    return "\n".join(out) + "\n"


def bare_tree(nodes: int, use_ports: bool) -> py_trees.behaviour.Behaviour:
    groups, leaves = _shape(nodes)
    kids = []
    for g in range(groups):
        ls = [BareCounter(f"l{g}_{i}", 3 + i % 5, use_ports, "/x0", f"/y{g}_{i}") for i in range(leaves)]
        kids.append(py_trees.composites.Parallel(name=f"g{g}", policy=ParallelPolicy.SuccessOnAll(synchronise=False),
                                                 children=ls))
    return py_trees.composites.Parallel(name="all", policy=ParallelPolicy.SuccessOnAll(synchronise=False), children=kids)


def _count(root: Any) -> int:
    return sum(1 for _ in root.iterate())


def _tick_cpu(bt: py_trees.trees.BehaviourTree, ticks: int, after: Callable[[], None] | None = None) -> float:
    t0 = time.process_time()
    if after is None:
        for _ in range(ticks):
            bt.tick()
    else:
        for _ in range(ticks):
            bt.tick()
            after()
    return time.process_time() - t0


class _Case:
    """One tree ready to tick: vtbt (log on/off) or bare py_trees (optionally with a snapshot visitor)."""

    def __init__(self, kind: str, nodes: int, use_ports: bool, path: str | None, logdir: str):
        py_trees.blackboard.Blackboard.clear()
        py_trees.blackboard.Blackboard.storage["/x0"] = 0
        self.after = None
        self.sink = None
        if kind.startswith("vtbt"):
            tree = load_tree(path)
            clock = SimClock()
            root = tree.build(RunContext(clock=clock))
            if kind == "vtbt":
                self.sink = open(os.path.join(logdir, f"events-{nodes}-{use_ports}.jsonl"), "w", buffering=1 << 16)
                mon = Monitor(self.sink, clock.now_s)
                attach(root, mon)
                self.after = mon.flush
        else:
            root = bare_tree(nodes, use_ports)
        self.bt = py_trees.trees.BehaviourTree(root)
        if kind == "bare+snapshot":
            self.bt.visitors.append(py_trees.visitors.SnapshotVisitor())
        self.nodes = _count(root)

    def measure(self, ticks: int) -> float:
        py_trees.blackboard.Blackboard.storage["/x0"] = 0
        return _tick_cpu(self.bt, ticks, self.after) / (ticks * self.nodes)

    def close(self) -> None:
        if self.sink:
            self.sink.close()


def compare(kinds: list[str], nodes: int, use_ports: bool, ticks: int, repeats: int, logdir: str) -> dict[str, float]:
    path = os.path.join(logdir, f"tree-{nodes}-{use_ports}.yaml")
    with open(path, "w") as f:
        f.write(tree_yaml(nodes, use_ports))
    cases = {k: _Case(k, nodes, use_ports, path, logdir) for k in kinds}
    for c in cases.values():  # warm up
        c.measure(max(5, ticks // 10))
    samples: dict[str, list[float]] = {k: [] for k in kinds}
    for _ in range(repeats):
        for k, c in cases.items():  # interleaved: machine noise hits every case alike
            samples[k].append(c.measure(ticks))
    for c in cases.values():
        c.close()
    out = {k: statistics.median(v) for k, v in samples.items()}
    out["nodes"] = next(iter(cases.values())).nodes
    return out


def load_times(nodes: int, repeats: int, logdir: str) -> tuple[float, float, int]:
    path = os.path.join(logdir, f"load-{nodes}.yaml")
    with open(path, "w") as f:
        f.write(tree_yaml(nodes, use_ports=True))
    lv, bd = [], []
    count = 0
    for _ in range(repeats):
        t0 = time.perf_counter()
        loader = Loader()
        tree = loader.wire(path)
        t1 = time.perf_counter()
        assert not loader.diags and tree is not None, loader.diags[:3]
        py_trees.blackboard.Blackboard.clear()
        root = tree.build()
        t2 = time.perf_counter()
        lv.append(t1 - t0)
        bd.append(t2 - t1)
        count = _count(root)
    return statistics.median(lv), statistics.median(bd), count


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="vtbt bench tree")
    ap.add_argument("--nodes", type=int, default=1000)
    ap.add_argument("--ticks", type=int, default=200)
    ap.add_argument("--repeats", type=int, default=7)
    ns = ap.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="vtbt-bench-") as d:
        print(f"vtbt bench tree: medians of {ns.repeats} interleaved repeats, CPU time (process_time)")
        print(f"\n1) tick cost, {ns.nodes}-node tree (parallels of counter leaves), event log on, {ns.ticks} ticks")
        for ports in (False, True):
            r = compare(["vtbt", "bare"], ns.nodes, ports, ns.ticks, ns.repeats, d)
            ratio = r["vtbt"] / r["bare"]
            what = "leaf reads+writes one value" if ports else "status-only leaves        "
            print(f"   {what}: vtbt {r['vtbt'] * 1e6:6.2f} us/node-tick  py_trees {r['bare'] * 1e6:6.2f}  "
                  f"ratio {ratio:.2f}  (target <= 1.2) [{int(r['nodes'])} nodes]")
        lv, bd, count = load_times(ns.nodes, max(5, ns.repeats), d)
        print(f"\n2) load + validate of a {count}-node YAML tree: {lv * 1e3:.1f} ms (target < 50 ms); "
              f"building the py_trees tree after it: {bd * 1e3:.1f} ms")
        print("\n3) monitoring cost per node-tick as the tree grows (event log on minus off)")
        for leaves in (100, 3000):
            r = compare(["vtbt", "vtbt-nolog", "bare", "bare+snapshot"], leaves, True, max(20, ns.ticks // 4),
                        ns.repeats, d)
            print(f"   {int(r['nodes']):5d} nodes: vtbt log {(r['vtbt'] - r['vtbt-nolog']) * 1e6:5.2f} us/node-tick "
                  f"(total {r['vtbt'] * 1e6:.2f}); py_trees SnapshotVisitor {(r['bare+snapshot'] - r['bare']) * 1e6:5.2f} "
                  f"us/node-tick (total {r['bare+snapshot'] * 1e6:.2f})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
