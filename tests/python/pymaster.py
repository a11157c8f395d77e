"""A co-simulation master in pure Python on fmpy's `FMU2Slave`, written from the description of
our master (crates/master/README.md, "Run sequence and coupling schemes") to cross-check it
(tests/python/test_importers.py, issue 7). It reads the same TOML scenario and makes the same
FMI calls in the same order, so on the same FMU binaries it must give the same numbers bit for
bit:

initialization
    every instance: `fmi2Instantiate(name, loggingOn = [fmu] logging)`; then, for each instance
    in `init_order` (else declaration order): `fmi2SetupExperiment(tolerance?, start, stop)`,
    `fmi2EnterInitializationMode`, the parameters (sorted by name, one `fmi2Set*` each), and
    only with `init_order`: its connected inputs (one batched `fmi2SetReal`/`Integer`/`Boolean`
    each, with the newest values of the instances initialised before it, else the inputs' start
    values), `fmi2ExitInitializationMode`, its outputs read and passed on. With
    `init_iterations = N` instead: no instance exits there; N passes (every instance in
    declaration order sets its inputs and reads its outputs, then every connection is passed
    on), then every instance sets its inputs, exits and reads, and all is passed on. Then one exchange in
    stepping order (set inputs, get outputs, pass on), then the inputs of every instance are
    set once more (declaration order), and the first row is recorded at `start`.
macro step n (fixed policy: `t_n = start + n * size`, the last step ends at `stop_time`)
    Gauss-Seidel: for each instance in `order`: set its inputs, `fmi2DoStep(t, h, true)`, read
    its outputs and pass them on at once. Jacobi: every instance sets its inputs and steps,
    then all outputs are read and passed on. Then the `[stop]` condition (with its `after`
    gate), then the row if an output interval is due (or the run stops).

The read buffers hold, per instance and type and without duplicates, the connection sources,
then the recorded variables, then the condition variables; a recorded value is the last value
read, as in our master. Only the fixed step policy is implemented.
"""
import pathlib
import re
import shutil
import tomllib

from ctypes import byref

from fmpy import calloc, extract, free, read_model_description
from fmpy.fmi1 import FMICallException, printLogMessage
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
from fmpy.logging import addLoggerProxy

# fmpy's native logger proxy (it formats the FMU's variadic message) forwards to ONE
# process-wide Python logger: the one of the callbacks last passed to addLoggerProxy. Every
# conftest.Logged registers its own and frees it with the instance, after which an FMU that
# logs through the proxy (fmpy's default callbacks, fmpy.ssp) calls freed memory and the
# process dies. `fmpy_callbacks` points the proxy at this logger, which is never freed.
_LOGGER = fmi2CallbackLoggerTYPE(printLogMessage)


def fmpy_callbacks():
    """Fresh fmi2CallbackFunctions with the never-freed logger behind fmpy's proxy (and the
    proxy re-pointed at it for everybody: call before running FMUs with fmpy's defaults too)."""
    cb = fmi2CallbackFunctions()
    cb.logger = _LOGGER
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(byref(cb))
    return cb

KINDS = ("real", "int", "bool")


def _kind(var):
    return {"Real": "real", "Integer": "int", "Enumeration": "int", "Boolean": "bool"}.get(var.type)


def _start(var, kind):
    s = var.start
    if s is None:
        return {"real": 0.0, "int": 0, "bool": False}[kind]
    if kind == "real":
        return float(s)
    if kind == "int":
        return int(s)
    return s in (True, "true", "1", 1)


class Scenario:
    """A scenario file with its `include`s merged the way crates/master/src/scenario.rs does:
    the included FMUs and connections first, an entry of the including file with the name of an
    included one merged into it (its parameters override), order/init_order of the including
    file winning."""

    def __init__(self, path):
        path = pathlib.Path(path).resolve()
        self.path = path
        raw = tomllib.loads(path.read_text())
        fmus, conns, order, init_order = {}, [], None, None
        for inc in raw.get("include", []):
            ip = (path.parent / inc).resolve()
            r = tomllib.loads(ip.read_text())
            for f in r.get("fmu", []):
                fmus[f["name"]] = {"path": (ip.parent, f.get("path")), "logging": f.get("logging", False),
                                   "parameters": dict(f.get("parameters", {}))}
            conns += [(c["from"], c["to"]) for c in r.get("connection", [])]
            order = r.get("order", order)
            init_order = r.get("init_order", init_order)
        for f in raw.get("fmu", []):
            e = fmus.setdefault(f["name"], {"path": None, "logging": False, "parameters": {}})
            if "path" in f:
                e["path"] = (path.parent, f["path"])
            if "logging" in f:
                e["logging"] = f["logging"]
            e["parameters"].update(f.get("parameters", {}))
        conns += [(c["from"], c["to"]) for c in raw.get("connection", [])]
        self.name = raw.get("name", path.stem)
        self.start_time = float(raw.get("start_time", 0.0))
        self.stop_time = float(raw["stop_time"])
        self.tolerance = raw.get("tolerance")
        self.coupling = raw.get("coupling", "gauss-seidel")
        self.fmus = fmus  # insertion order = declaration order
        self.names = list(fmus)
        self.order = raw.get("order", order) or self.names
        self.init_order = raw.get("init_order", init_order)
        self.init_iterations = int(raw.get("init_iterations", 0))
        self.connections = conns
        step = raw["step"]
        if step.get("policy", "fixed") != "fixed":
            raise NotImplementedError("pymaster implements the fixed step policy only")
        self.step_size = float(step["size"])
        self.stop = raw.get("stop")
        out = raw.get("output", {})
        self.output_variables = out.get("variables", [])
        self.output_interval = out.get("interval")

    def fmu_path(self, name, fmu_dir=None):
        """The FMU file of an instance: `target/...` paths are taken from `fmu_dir` if given."""
        base, p = self.fmus[name]["path"]
        p = pathlib.Path(p)
        if fmu_dir is not None and p.parts[:2] == ("target", "fmu"):
            return pathlib.Path(fmu_dir).joinpath(*p.parts[2:])
        for cand in (base / p, self.path.parent.parent / p):
            if cand.exists():
                return cand
        return base / p


def split_ref(ref):
    inst, var = ref.strip().split(".", 1)
    return inst, var


_OPS = {"<": lambda a, b: a < b, "<=": lambda a, b: a <= b, ">": lambda a, b: a > b,
        ">=": lambda a, b: a >= b, "==": lambda a, b: a == b, "!=": lambda a, b: a != b}


def parse_condition(text):
    """`inst.var op value (and ...)*`; a bare `inst.var` means `!= 0` (crates/master/src/expr.rs)."""
    terms = []
    for part in re.split(r"\s+and\s+", text.strip()):
        m = re.fullmatch(r"\s*(\S+?)\s*(<=|>=|==|!=|<|>)\s*(\S+)\s*", part)
        if m:
            v = {"true": 1.0, "false": 0.0}.get(m.group(3))
            terms.append((split_ref(m.group(1)), m.group(2), float(m.group(3)) if v is None else v))
        else:
            terms.append((split_ref(part), "!=", 0.0))
    return terms


class Node:
    def __init__(self, name, path, logging):
        self.name = name
        self.md = read_model_description(str(path))
        self.unzip = extract(str(path))
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.unzip,
                             modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.callbacks = fmpy_callbacks()
        self.fmu.instantiate(visible=False, callbacks=self.callbacks, loggingOn=logging)
        self.var = {v.name: v for v in self.md.modelVariables}
        # read buffers (vr list, values) and connected inputs (vr list, values) per kind
        self.r = {k: ([], []) for k in KINDS}
        self.i = {k: ([], []) for k in KINDS}
        self.params = []

    def read_slot(self, kind, vr):
        vrs, vals = self.r[kind]
        if vr in vrs:
            return vrs.index(vr)
        vrs.append(vr)
        vals.append({"real": 0.0, "int": 0, "bool": False}[kind])
        return len(vrs) - 1

    def input_slot(self, kind, var):
        vrs, vals = self.i[kind]
        vrs.append(var.valueReference)
        vals.append(_start(var, kind))
        return len(vrs) - 1

    def set_inputs(self):
        f = self.fmu
        if self.i["real"][0]:
            f.setReal(*self.i["real"])
        if self.i["int"][0]:
            f.setInteger(*self.i["int"])
        if self.i["bool"][0]:
            f.setBoolean(*self.i["bool"])

    def get_outputs(self):
        f = self.fmu
        for kind, get in (("real", f.getReal), ("int", f.getInteger), ("bool", f.getBoolean)):
            vrs, vals = self.r[kind]
            if vrs:
                vals[:] = get(vrs)

    def set_param(self, name, value):
        v = self.var[name]
        vr = [v.valueReference]
        if v.type == "Real":
            self.fmu.setReal(vr, [float(value)])
        elif v.type in ("Integer", "Enumeration"):
            self.fmu.setInteger(vr, [int(value)])
        elif v.type == "Boolean":
            self.fmu.setBoolean(vr, [bool(value)])
        elif v.type == "String":
            self.fmu.setString(vr, [str(value)])
        else:
            raise TypeError(f"{self.name}.{name}: type {v.type}")

    def close(self):
        try:
            self.fmu.freeInstance()
        finally:
            shutil.rmtree(self.unzip, ignore_errors=True)


class Result:
    """Recorded rows; `failed_step` is the index of the macro step whose FMI call failed (the
    emulations of other importers record up to it instead of raising)."""

    def __init__(self, columns, times, rows, status, stop_time, steps, failed_step=None):
        self.failed_step = failed_step
        self.columns = columns
        self.times = times
        self.rows = rows
        self.status = status
        self.stop_time = stop_time
        self.macro_steps = steps


class PyMaster:
    """Runs a `Scenario` through FMU2Slave. `coupling` overrides the scenario's scheme."""

    def __init__(self, scenario, fmu_dir=None, coupling=None, time_grid="master"):
        self.sc = scenario
        self.coupling = coupling or scenario.coupling
        # "master": t_n = start + n * size (ours); "ns": libcosim's grid, t_n = (n * size_ns) / 1e9
        # (integer nanoseconds converted to seconds), h = t_n+1 - t_n; "accumulate": fmpy.ssp's,
        # t_n+1 = t_n + size with h = size. Only for measuring what the time grid alone changes.
        self.time_grid = time_grid
        sc = scenario
        self.nodes = [Node(n, sc.fmu_path(n, fmu_dir), sc.fmus[n]["logging"]) for n in sc.names]
        self.index = {n: i for i, n in enumerate(sc.names)}
        # links[src node][kind] = [(src slot, dst node, dst slot)]
        self.links = [{k: [] for k in KINDS} for _ in self.nodes]
        for a, b in sc.connections:
            (si, sv), (di, dv) = [(self.index[i], v) for i, v in map(split_ref, (a, b))]
            svar, dvar = self.nodes[si].var[sv], self.nodes[di].var[dv]
            kind = _kind(svar)
            if kind is None or _kind(dvar) != kind:
                raise NotImplementedError(f"connection {a} -> {b}: {svar.type} -> {dvar.type}")
            s = self.nodes[si].read_slot(kind, svar.valueReference)
            d = self.nodes[di].input_slot(kind, dvar)
            self.links[si][kind].append((s, di, d))
        for n, node in zip(sc.names, self.nodes):
            node.params = sorted(sc.fmus[n]["parameters"].items())
        if sc.output_variables:
            refs = [split_ref(r) for r in sc.output_variables]
        else:
            refs = [(n, v.name) for n, node in zip(sc.names, self.nodes) for v in node.md.modelVariables
                    if v.causality == "output" and _kind(v) is not None]
        self.columns = [f"{i}.{v}" for i, v in refs]
        self.probes = [self._probe(i, v) for i, v in refs]
        self.stop = self.after = None
        if sc.stop:
            self.stop = [(self._probe(*ref), op, c) for ref, op, c in parse_condition(sc.stop["condition"])]
            if "after" in sc.stop:
                self.after = [(self._probe(*ref), op, c) for ref, op, c in parse_condition(sc.stop["after"])]

    def _probe(self, inst, var):
        node = self.nodes[self.index[inst]]
        v = node.var[var]
        kind = _kind(v)
        return node, kind, node.read_slot(kind, v.valueReference)

    @staticmethod
    def _value(probe):
        node, kind, slot = probe
        x = node.r[kind][1][slot]
        if kind == "bool":
            return 1.0 if x else 0.0
        return float(x)

    def _holds(self, cond):
        return all(_OPS[op](self._value(p), c) for p, op, c in cond)

    def _scatter(self, i):
        src = self.nodes[i]
        for kind in KINDS:
            vals = src.r[kind][1]
            for s, di, d in self.links[i][kind]:
                self.nodes[di].i[kind][1][d] = vals[s]

    def _row(self):
        return [self._value(p) for p in self.probes]

    def run(self):
        sc, nodes = self.sc, self.nodes
        start, stop_time, size = sc.start_time, sc.stop_time, sc.step_size
        seq = [self.index[n] for n in sc.init_order] if sc.init_order else list(range(len(nodes)))
        order = [self.index[n] for n in sc.order]
        iterations = sc.init_iterations
        sequential = sc.init_order is not None and iterations == 0
        for i in seq:
            f = nodes[i].fmu
            f.setupExperiment(tolerance=sc.tolerance, startTime=start, stopTime=stop_time)
            f.enterInitializationMode()
            for name, value in nodes[i].params:
                nodes[i].set_param(name, value)
            if iterations:
                continue
            if sequential:
                nodes[i].set_inputs()
            f.exitInitializationMode()
            if sequential:
                nodes[i].get_outputs()
                self._scatter(i)
        if iterations:
            # `init_iterations`: Jacobi passes in initialization mode, then every instance exits
            for _ in range(iterations):
                for n in nodes:
                    n.set_inputs()
                    n.get_outputs()
                for i in range(len(nodes)):
                    self._scatter(i)
            for n in nodes:
                n.set_inputs()
                n.fmu.exitInitializationMode()
                n.get_outputs()
            for i in range(len(nodes)):
                self._scatter(i)
        for i in order:
            nodes[i].set_inputs()
            nodes[i].get_outputs()
            self._scatter(i)
        for node in nodes:
            node.set_inputs()
        times, rows = [start], [self._row()]

        eps = size * 1e-9
        interval = sc.output_interval
        next_out_k = 1
        gate_open = self.after is None or self._holds(self.after)
        status, t, steps, recorded_last = "completed", start, 0, True
        while t < stop_time - eps:
            if self.time_grid == "ns":
                t_next = start + ((steps + 1) * round(size * 1e9)) / 1e9
            elif self.time_grid == "accumulate":
                t_next = t + size
            else:
                t_next = start + (steps + 1) * size
            if t_next > stop_time - eps:
                t_next = stop_time
            h = size if self.time_grid == "accumulate" else t_next - t
            if self.coupling == "gauss-seidel":
                for i in order:
                    nodes[i].set_inputs()
                    nodes[i].fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h,
                                        noSetFMUStatePriorToCurrentPoint=True)
                    nodes[i].get_outputs()
                    self._scatter(i)
            elif self.coupling == "jacobi":
                for i in order:
                    nodes[i].set_inputs()
                    nodes[i].fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h,
                                        noSetFMUStatePriorToCurrentPoint=True)
                for i in order:
                    nodes[i].get_outputs()
                    self._scatter(i)
            else:
                raise ValueError(self.coupling)
            steps += 1
            t = t_next
            if not gate_open:
                gate_open = self.after is not None and self._holds(self.after)
            if gate_open and self.stop is not None and self._holds(self.stop):
                status = "stopped"
            if interval is None:
                due = True
            else:
                due = t >= start + next_out_k * interval - eps
                while t >= start + next_out_k * interval - eps:
                    next_out_k += 1
            recorded_last = False
            if due or status != "completed":
                times.append(t)
                rows.append(self._row())
                recorded_last = True
            if status != "completed":
                break
        if not recorded_last:
            times.append(t)
            rows.append(self._row())
        for node in nodes:
            node.fmu.terminate()
        return Result(self.columns, times, rows, status, t, steps)

    def close(self):
        for node in self.nodes:
            node.close()


def run_scenario(path, fmu_dir=None, coupling=None, time_grid="master"):
    m = PyMaster(Scenario(path), fmu_dir=fmu_dir, coupling=coupling, time_grid=time_grid)
    try:
        return m.run()
    finally:
        m.close()


# ---- the algorithms of the other importers, on the exported SSP ------------------------------
# These reproduce, call for call, what libcosim (libcosimpy 0.0.6) and fmpy.ssp (fmpy 0.3.32)
# do with an SSP, so that a test can show that each of them runs our SSP exactly as its own
# algorithm says, and which part of that algorithm makes it differ from our master.

_SSD = "{http://ssp-standard.org/SSP1/SystemStructureDescription}"
_SSV = "{http://ssp-standard.org/SSP1/SystemStructureParameterValues}"
_SSC = "{http://ssp-standard.org/SSP1/SystemStructureCommon}"


class Ssp:
    """An SSP 1.0 archive: extracted, the SSD read with xml.etree (independent of fmpy.ssp)."""

    def __init__(self, path):
        import tempfile
        import xml.etree.ElementTree as ET
        import zipfile
        self.dir = pathlib.Path(tempfile.mkdtemp(prefix="pymaster-ssp-"))
        with zipfile.ZipFile(path) as z:
            z.extractall(self.dir)
        root = ET.parse(self.dir / "SystemStructure.ssd").getroot()
        system = root.find(f"{_SSD}System")
        self.components = []  # (name, source, [(connector, kind, type)], [(parameter, type, text)])
        for c in system.find(f"{_SSD}Elements").findall(f"{_SSD}Component"):
            connectors = []
            for k in c.find(f"{_SSD}Connectors").findall(f"{_SSD}Connector"):
                ty = next(iter(k)).tag.replace(_SSC, "")
                connectors.append((k.get("name"), k.get("kind"), ty))
            params = []
            for p in c.iter(f"{_SSV}Parameter"):
                v = next(iter(p))
                params.append((p.get("name"), v.tag.replace(_SSV, ""), v.get("value")))
            self.components.append((c.get("name"), c.get("source"), connectors, params))
        self.connections = [(k.get("startElement"), k.get("startConnector"), k.get("endElement"),
                             k.get("endConnector"))
                            for k in system.find(f"{_SSD}Connections").findall(f"{_SSD}Connection")]

    def fmu(self, source):
        return self.dir / source

    def close(self):
        shutil.rmtree(self.dir, ignore_errors=True)


def _ssv_value(ty, text):
    if ty == "Real":
        return float(text)
    if ty == "Integer":
        return int(text)
    if ty == "Boolean":
        return text in ("true", "1")
    return text


def _set_batched(node, values):
    """Values {name: python value} set with one fmi2Set* per type: Real, Integer, Boolean, String."""
    groups = {"Real": ([], []), "Integer": ([], []), "Boolean": ([], []), "String": ([], [])}
    for name, value in values:
        v = node.var[name]
        ty = "Integer" if v.type == "Enumeration" else v.type
        groups[ty][0].append(v.valueReference)
        groups[ty][1].append(value)
    f = node.fmu
    for ty, setter in (("Real", f.setReal), ("Integer", f.setInteger), ("Boolean", f.setBoolean),
                       ("String", f.setString)):
        if groups[ty][0]:
            setter(*groups[ty])


class _SspRun:
    def __init__(self, ssp_path):
        self.ssp = Ssp(ssp_path)
        self.nodes = [Node(name, self.ssp.fmu(src), False) for name, src, _, _ in self.ssp.components]
        self.by_name = {n.name: n for n in self.nodes}

    def close(self):
        for n in self.nodes:
            n.close()
        self.ssp.close()


class LibcosimAlgorithm(_SspRun):
    """libcosim's fixed_step_algorithm on an SSP (libcosim src/cosim/algorithm/
    fixed_step_algorithm.cpp, slave_simulator.cpp, fmi/v2/fmu.cpp, ssp/ssp_loader.cpp):

    - FMI 2.0 Enumeration variables are not supported: they are dropped from the model (a warning
      each), so SSP parameter values for them are ignored ("No such variable");
    - the other SSP parameter values are set in the Instantiated state (one batched fmi2Set* per
      type), then fmi2SetupExperiment(start, no tolerance, no stop time) and
      fmi2EnterInitializationMode, and all exposed variables are read;
    - N = number of components iterations in Initialization Mode: every component sets what
      was set since its last set (first the parameters again, then the connected inputs) and
      reads its variables, then every connection is transferred;
    - then each component sets its inputs, calls fmi2ExitInitializationMode and reads; transfer;
    - each macro step (Jacobi): every component sets its inputs, steps from t_n to t_n+1 on
      libcosim's integer-nanosecond grid (t = ns / 1e9 in double, h = t_n+1 - t_n) and reads;
      then every connection is transferred.
    """

    def __init__(self, ssp_path, step_size, stop_time):
        super().__init__(ssp_path)
        self.step_ns = round(step_size * 1e9)
        self.n_steps = round(stop_time * 1e9) // self.step_ns
        for name, _, _, params in self.ssp.components:
            node = self.by_name[name]
            node.params = [(p, _ssv_value(ty, text)) for p, ty, text in params
                           if node.var[p].type != "Enumeration"]
        self.links = []  # (src node, kind, src slot, dst node, dst slot)
        for se, sc, ee, ec in self.ssp.connections:
            s, d = self.by_name[se], self.by_name[ee]
            kind = _kind(s.var[sc])
            self.links.append((s, kind, s.read_slot(kind, s.var[sc].valueReference), d,
                               d.input_slot(kind, d.var[ec])))
        self.columns, self.probes = [], []
        for n in self.nodes:
            for v in n.md.modelVariables:
                if v.causality == "output" and v.type != "Enumeration" and _kind(v):
                    self.columns.append(f"{n.name}.{v.name}")
                    self.probes.append((n, _kind(v), n.read_slot(_kind(v), v.valueReference)))

    def _transfer(self):
        for s, kind, ss, d, ds in self.links:
            d.i[kind][1][ds] = s.r[kind][1][ss]

    def run(self):
        """The rows after each step; `failed_step` = -1 when the initialization failed."""
        nodes = self.nodes
        try:
            for n in nodes:
                _set_batched(n, n.params)
            for n in nodes:
                n.fmu.setupExperiment(startTime=0.0)
                n.fmu.enterInitializationMode()
                n.get_outputs()
            for it in range(len(nodes)):
                for n in nodes:
                    if it == 0:
                        _set_batched(n, n.params)
                    else:
                        n.set_inputs()
                    n.get_outputs()
                self._transfer()
            for n in nodes:
                n.set_inputs()
                n.fmu.exitInitializationMode()
                n.get_outputs()
        except FMICallException:
            return Result(self.columns, [], [], "error", 0.0, 0, failed_step=-1)
        self._transfer()
        times, rows = [], []
        for k in range(self.n_steps):
            t = (k * self.step_ns) / 1e9
            h = ((k + 1) * self.step_ns) / 1e9 - t
            try:
                for n in nodes:
                    n.set_inputs()
                    n.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h,
                                 noSetFMUStatePriorToCurrentPoint=True)
                    n.get_outputs()
            except FMICallException:
                return Result(self.columns, times, rows, "error", t, k, failed_step=k)
            self._transfer()
            times.append(((k + 1) * self.step_ns) / 1e9)
            rows.append([PyMaster._value(p) for p in self.probes])
        for n in nodes:
            n.fmu.terminate()
        return Result(self.columns, times, rows, "completed", times[-1], self.n_steps)


class FmpySspAlgorithm(_SspRun):
    """fmpy.ssp.simulation.simulate_ssp (fmpy 0.3.32) on an SSP, given the SSD's inline
    parameters as a parameter set with typed values, and with String support added to its
    set_value (without it fmpy cannot run our SSP at all; see test_importers.py):

    - the connections as fmpy.ssp.ssd.get_connections resolves them (`fmpy_connections`);
    - every connector value starts at 0.0;
    - per component, in SSD order: fmi2Instantiate, fmi2SetupExperiment(start, no tolerance, no
      stop time), the parameters one fmi2Set* each, fmi2EnterInitializationMode,
      fmi2ExitInitializationMode -- no input is set and no value exchanged before the first step;
    - each step (Jacobi): per component, every input connector (connected or not) set one by
      one to its connector value (0.0 until a connection delivered one), fmi2DoStep(time,
      step_size), every output connector read one by one; then the connections copy values;
      `time += step_size` while `time < stop_time`.
    """

    def __init__(self, ssp_path, step_size, stop_time):
        super().__init__(ssp_path)
        self.step, self.stop = step_size, stop_time
        self.value = {}  # (component, connector) -> value
        for name, _, connectors, params in self.ssp.components:
            node = self.by_name[name]
            node.params = [(p, _ssv_value(ty, text)) for p, ty, text in params]
            node.inputs = [c for c, kind, _ in connectors if kind == "input"]
            node.outputs = [c for c, kind, _ in connectors if kind == "output"]
            for c, _, _ in connectors:
                self.value[(name, c)] = 0.0
        self.columns = [f"{n}.{c}" for n, _, connectors, _ in self.ssp.components for c, _, _ in connectors]
        self.links = self.fmpy_connections(self.ssp)

    @staticmethod
    def fmpy_connections(ssp):
        """(source, destination) pairs as fmpy.ssp.ssd.get_connections resolves them: for each
        input connector of each component (SSD order) the connection ending there -- and for an
        input without one, the source found for the input before it (the loop variable
        `start_p` is left over from the previous connector), so unconnected inputs are wired to
        an unrelated output."""
        links, start = [], None
        for name, _, connectors, _ in ssp.components:
            for c, kind, _ in connectors:
                if kind != "input":
                    continue
                for se, sc, ee, ec in ssp.connections:
                    if (ee, ec) == (name, c):
                        start = (se, sc)
                        break
                    if (se, sc) == (name, c):
                        start = (ee, ec)
                        break
                if start is None:
                    raise UnboundLocalError("start_p")
                links.append((start, (name, c)))
        return links

    def _set(self, node, name, value):
        v = node.var[name]
        vr = [v.valueReference]
        if v.type == "Real":
            node.fmu.setReal(vr, [float(value)])
        elif v.type in ("Integer", "Enumeration"):
            node.fmu.setInteger(vr, [int(value)])
        elif v.type == "Boolean":
            node.fmu.setBoolean(vr, [value != 0.0])
        else:
            node.fmu.setString(vr, [value])

    def _get(self, node, name):
        v = node.var[name]
        vr = [v.valueReference]
        if v.type == "Real":
            return node.fmu.getReal(vr)[0]
        if v.type in ("Integer", "Enumeration"):
            return node.fmu.getInteger(vr)[0]
        return node.fmu.getBoolean(vr)[0] != 0

    def run(self):
        """The rows after each step; `failed_step` = -1 when the initialization failed."""
        try:
            for n in self.nodes:
                n.fmu.setupExperiment(startTime=0.0)
                for p, value in n.params:
                    self._set(n, p, value)
                n.fmu.enterInitializationMode()
                n.fmu.exitInitializationMode()
        except FMICallException:
            return Result(self.columns, [], [], "error", 0.0, 0, failed_step=-1)
        time, times, rows, steps = 0.0, [], [], 0
        while time < self.stop:
            try:
                for n in self.nodes:
                    for c in n.inputs:
                        self._set(n, c, self.value[(n.name, c)])
                    n.fmu.doStep(currentCommunicationPoint=time, communicationStepSize=self.step)
                    for c in n.outputs:
                        self.value[(n.name, c)] = self._get(n, c)
            except FMICallException:
                return Result(self.columns, times, rows, "error", time, steps, failed_step=steps)
            for src, dst in self.links:
                self.value[dst] = self.value[src]
            times.append(time)
            rows.append([float(self.value[tuple(c.split(".", 1))]) for c in self.columns])
            time += self.step
            steps += 1
        for n in self.nodes:
            n.fmu.terminate()
        return Result(self.columns, times, rows, "completed", time, steps)


# ---- libcosimpy itself -----------------------------------------------------------------------

def run_libcosim(ssp, columns, n_steps, step_size):
    """libcosimpy on the SSP with a fixed step, one step at a time; `columns` ("inst.var") read
    after each step with the last-value observer. Returns (rows, index of the failed step or
    None)."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)
    ex = CosimExecution.from_ssp_file(ssp_path=str(ssp), step_size=round(step_size * 1e9))
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    idx = {i.name.decode(): i.index for i in ex.slave_infos()}
    variables = {}
    read = {}
    for j, c in enumerate(columns):
        inst, var = c.split(".", 1)
        if inst not in variables:
            variables[inst] = {v.name.decode(): (v.reference, v.type) for v in ex.slave_variables(idx[inst])}
        ref, ty = variables[inst][var]
        read.setdefault((idx[inst], ty), []).append((j, ref))
    get = {0: obs.last_real_values, 1: obs.last_integer_values, 3: obs.last_boolean_values}
    rows = []
    for k in range(n_steps):
        if not ex.step(1):
            return rows, k
        row = [0.0] * len(columns)
        for (slave, ty), lst in read.items():
            for (j, _), v in zip(lst, get[ty](slave, [ref for _, ref in lst])):
                row[j] = float(v)
        rows.append(row)
    return rows, None


def run_libcosim_isolated(ssp, columns, n_steps, step_size):
    """`run_libcosim` in a child process: an FMU error inside one of libcosim's worker threads
    during initialization is not caught there and aborts the process (std::terminate).
    Returns (rows, failed step or None, None) or, when the child died, ([], -1, its stderr)."""
    import json
    import subprocess
    import sys
    import tempfile
    import numpy as np
    with tempfile.TemporaryDirectory(prefix="pymaster-libcosim-") as d:
        spec = pathlib.Path(d) / "spec.json"
        out = pathlib.Path(d) / "rows.npy"
        spec.write_text(json.dumps({"ssp": str(ssp), "columns": list(columns), "n_steps": n_steps,
                                    "step_size": step_size, "out": str(out)}))
        p = subprocess.run([sys.executable, __file__, "libcosim", str(spec)], capture_output=True, text=True)
        if p.returncode != 0:
            return [], -1, p.stderr[-4000:]
        result = json.loads(p.stdout.strip().splitlines()[-1])
        rows = np.load(out) if result["rows"] else np.zeros((0, len(columns)))
        return rows, result["failed"], None


if __name__ == "__main__":
    import json
    import sys
    if sys.argv[1:2] == ["libcosim"]:
        import numpy as np
        spec = json.loads(pathlib.Path(sys.argv[2]).read_text())
        rows, failed = run_libcosim(spec["ssp"], spec["columns"], spec["n_steps"], spec["step_size"])
        if rows:
            np.save(spec["out"], np.asarray(rows, dtype=float))
        print(json.dumps({"rows": len(rows), "failed": failed}))
