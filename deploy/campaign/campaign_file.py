"""The campaign file: reading and validating it, expanding its points, writing their scenarios.

    campaign = load("deploy/campaigns/speed-log-bias.yaml")   # CampaignError names file:line: key
    for point in campaign.points: point.id, point.values          # {"vehicle.start.lat_deg": 10.0, ...}
    text = campaign.scenario_text(point)                          # the base scenario, values replaced

Python, not C++: the runner is orchestration (processes, files, tables, plots), and PyYAML's
compose() keeps every node's line and character offsets, which give both the error marks and an
exact edit of the base scenario's text (only the swept scalars change; comments, layout and every
other number stay as written, so a point's run is the base scenario's but for its values).
"""
import itertools
import json
import math
import os
import random
import re
from dataclasses import dataclass, field
from statistics import NormalDist

import yaml

MODES = ("distributed", "local")
DESIGNS = ("grid", "random", "lhs")
DISTRIBUTIONS = ("values", "linspace", "uniform", "normal")
REDUCTIONS = ("max_abs", "final", "rms", "mean")
TRUTH_COLUMNS = ("alpha", "beta", "gamma", "delta")   # truth.csv's state columns (radians)
BUILTIN_METRICS = ("max_abs_alpha_deg", "final_alpha_deg", "t_1e_s", "t_1pct_settle_s")
MAX_POINTS = 100000
NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$")
METRIC_RE = re.compile(r"^[a-z][a-z0-9_]{0,63}$")
INT_RE = re.compile(r"^[-+]?[0-9]+$")
# YAML 1.2 numbers (PyYAML's 1.1 resolver reads 1e-5 as a string; yaml-cpp, the scenario's
# reader, as a number: this module follows yaml-cpp).
FLOAT_RE = re.compile(r"^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$")


class CampaignError(ValueError):
    """A campaign file (or its base scenario) that cannot run; the message names file, line, key."""


@dataclass(frozen=True)
class Parameter:
    key: str            # dotted key of the scenario file ("vehicle.legs.0.speed")
    kind: str           # one of DISTRIBUTIONS
    args: tuple         # values: the list; linspace: (a, b, n); uniform: (a, b); normal: (mean, std)
    line: int           # where the campaign file names it

    @property
    def listed(self):
        """The values of a values/linspace parameter (the campaign is grouped by them), else None."""
        if self.kind == "values":
            return list(self.args)
        if self.kind == "linspace":
            a, b, n = self.args
            # The last is b itself: a + (n-1) * ((b-a)/(n-1)) may miss it by an ulp.
            return [float(a + i * ((b - a) / (n - 1))) if i < n - 1 else float(b) for i in range(n)]
        return None

    def draw(self, u):
        """The value at the quantile u in [0, 1) (random and lhs designs)."""
        listed = self.listed
        if listed is not None:
            return listed[min(int(u * len(listed)), len(listed) - 1)]
        if self.kind == "uniform":
            a, b = self.args
            return a + (b - a) * u
        mean, std = self.args
        return NormalDist(mean, std).inv_cdf(max(u, 2.0 ** -53))   # u = 0 would be -inf


@dataclass(frozen=True)
class Metric:
    name: str
    column: str
    reduce: str
    t_from: float = None   # seconds; None: from the start
    t_to: float = None     # seconds; None: to the end


@dataclass(frozen=True)
class Point:
    index: int
    id: str
    values: dict           # parameter key -> value (int, float or str)


@dataclass
class Campaign:
    path: str              # the campaign file
    text: str              # its text
    name: str
    scenario_path: str     # the base scenario (absolute)
    scenario_text: str
    mode: str
    seed: int
    design: str
    samples: int
    parameters: list
    metrics: list
    points: list = field(default_factory=list)
    _targets: dict = field(default_factory=dict)   # parameter key -> (start, end) in scenario_text
    _extra_edits: list = field(default_factory=list)  # (start, end, text) applied to every point

    def metric_names(self):
        return list(BUILTIN_METRICS) + [m.name for m in self.metrics]

    def parameter_line(self, key):
        for p in self.parameters:
            if p.key == key:
                return p.line
        return None

    def point_scenario(self, point):
        """The base scenario's text with this point's values in place of the swept scalars."""
        edits = [(s, e, yaml_scalar(point.values[k])) for k, (s, e) in self._targets.items()]
        text = self.scenario_text
        for start, end, new in sorted(edits + self._extra_edits, reverse=True):
            text = text[:start] + new + text[end:]
        assigned = ", ".join(f"{k}={yaml_scalar(v)}" for k, v in point.values.items())
        return f"# campaign {self.name}, point {point.id}: {assigned}\n" + text


def yaml_scalar(value):
    """A value as YAML text that yaml-cpp reads back exactly (floats: the shortest repr)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if value.is_integer() and abs(value) < 2.0 ** 53:
            return str(int(value))     # the same double, and valid for integer keys too
        return repr(value)
    return json.dumps(value)           # a double-quoted YAML scalar


def scalar_value(node):
    """A scalar node's value as the scenario's reader sees it: int, float or str."""
    if node.style is None:             # plain: numbers as yaml-cpp reads them
        if INT_RE.match(node.value):
            return int(node.value)
        if FLOAT_RE.match(node.value):
            return float(node.value)
    return node.value


class _File:
    """Errors of one file, with its marks."""

    def __init__(self, path):
        self.path = path

    def fail(self, node, key, message):
        line = node.start_mark.line + 1 if node is not None else 1
        raise CampaignError(f"{self.path}:{line}: {key}: {message}")


def _compose(path, what):
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except FileNotFoundError:
        raise CampaignError(f"{path}: {what} not found") from None
    except (OSError, UnicodeDecodeError) as e:
        raise CampaignError(f"{path}: cannot read the {what} ({e})") from None
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f":{mark.line + 1}" if mark else ""
        context = getattr(e, "context_mark", None)
        since = f"; {e.context} at line {context.line + 1}" if context and getattr(e, "context", None) else ""
        raise CampaignError(f"{path}{where}: not valid YAML ({getattr(e, 'problem', e)}{since})") from None
    return text, node


def _mapping(f, node, key, known):
    """A mapping node's entries {name: (key node, value node)}; unknown and repeated keys refused."""
    if not isinstance(node, yaml.MappingNode):
        f.fail(node, key, f"must be a mapping (keys: {', '.join(known) if known else 'any'})")
    entries = {}
    for k, v in node.value:
        name = k.value if isinstance(k, yaml.ScalarNode) else None
        full = f"{key}.{name}" if key else str(name)
        if name is None:
            f.fail(k, key or "(top level)", "keys must be plain names")
        if name in entries:
            f.fail(k, full, f"given twice (first at line {entries[name][0].start_mark.line + 1})")
        if known is not None and name not in known:
            f.fail(k, full, f"unknown key (known keys here: {', '.join(known)})")
        entries[name] = (k, v)
    return entries


def _scalar(f, node, key):
    if not isinstance(node, yaml.ScalarNode):
        f.fail(node, key, "must be a single value, not a list or a mapping")
    return scalar_value(node)


def _number(f, node, key, allowed="any finite number"):
    v = _scalar(f, node, key)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        f.fail(node, key, f"must be a number (got {node.value!r}; allowed: {allowed})")
    return v


def _integer(f, node, key, lo, hi):
    v = _scalar(f, node, key)
    if not isinstance(v, int) or not lo <= v <= hi:
        f.fail(node, key, f"value {node.value!r} is not allowed (allowed: an integer in [{lo}, {hi}])")
    return v


def _choice(f, node, key, choices):
    v = _scalar(f, node, key)
    if v not in choices:
        f.fail(node, key, f"value {node.value!r} is not allowed (allowed: {', '.join(choices)})")
    return v


def _parameter(f, key, node):
    spec = _mapping(f, node, key, DISTRIBUTIONS)
    if len(spec) != 1:
        f.fail(node, key, f"needs exactly one of {', '.join(DISTRIBUTIONS)} (got {len(spec)})")
    (kind, (_, v)), = spec.items()
    full = f"{key}.{kind}"
    line = node.start_mark.line + 1
    if kind == "normal":
        m = _mapping(f, v, full, ("mean", "std"))
        for need in ("mean", "std"):
            if need not in m:
                f.fail(v, f"{full}.{need}", "missing (normal needs mean and std)")
        mean = float(_number(f, m["mean"][1], f"{full}.mean"))
        std = float(_number(f, m["std"][1], f"{full}.std", "> 0"))
        if std <= 0:
            f.fail(m["std"][1], f"{full}.std", f"value {std!r} is out of range (allowed > 0)")
        return Parameter(key, kind, (mean, std), line)
    if not isinstance(v, yaml.SequenceNode):
        f.fail(v, full, "must be a list")
    items = v.value
    if kind == "values":
        if not items:
            f.fail(v, full, "is empty (allowed: 1 or more values)")
        values = []
        for i, item in enumerate(items):
            x = _scalar(f, item, f"{full}[{i}]")
            if isinstance(x, float) and not math.isfinite(x):
                f.fail(item, f"{full}[{i}]", f"value {item.value!r} is not finite")
            if x in values:
                f.fail(item, f"{full}[{i}]", f"value {item.value!r} is listed twice")
            values.append(x)
        return Parameter(key, kind, tuple(values), line)
    if kind == "linspace":
        if len(items) != 3:
            f.fail(v, full, f"needs [first, last, count] (got {len(items)} values)")
        a = float(_number(f, items[0], f"{full}[0]"))
        b = float(_number(f, items[1], f"{full}[1]"))
        n = _integer(f, items[2], f"{full}[2]", 2, MAX_POINTS)
        if a == b:
            f.fail(v, full, f"first and last are both {a!r} (allowed: two different numbers)")
        return Parameter(key, kind, (a, b, n), line)
    if len(items) != 2:                 # uniform
        f.fail(v, full, f"needs [low, high] (got {len(items)} values)")
    a = float(_number(f, items[0], f"{full}[0]"))
    b = float(_number(f, items[1], f"{full}[1]", f"> {a!r}"))
    if not a < b:
        f.fail(items[1], f"{full}[1]", f"value {b!r} is out of range (allowed > low, {a!r})")
    return Parameter(key, kind, (a, b), line)


def _metric(f, name, knode, node):
    if not METRIC_RE.match(name):
        f.fail(knode, f"metrics.{name}", "a metric's name must match [a-z][a-z0-9_]* (at most 64 characters)")
    if name in BUILTIN_METRICS:
        f.fail(knode, f"metrics.{name}", f"is a built-in metric (built in: {', '.join(BUILTIN_METRICS)})")
    key = f"metrics.{name}"
    m = _mapping(f, node, key, ("column", "reduce", "from", "to"))
    for need in ("column", "reduce"):
        if need not in m:
            f.fail(node, f"{key}.{need}", "missing (a metric needs column and reduce)")
    column = _choice(f, m["column"][1], f"{key}.column", TRUTH_COLUMNS)
    reduce = _choice(f, m["reduce"][1], f"{key}.reduce", REDUCTIONS)
    window = {}
    for end in ("from", "to"):
        if end in m:
            if reduce == "final":
                f.fail(m[end][0], f"{key}.{end}", "a window does not apply to reduce: final")
            window[end] = float(_number(f, m[end][1], f"{key}.{end}", ">= 0 (seconds)"))
            if window[end] < 0:
                f.fail(m[end][1], f"{key}.{end}", f"value {window[end]!r} is out of range (allowed >= 0 s)")
    if "from" in window and "to" in window and not window["from"] < window["to"]:
        f.fail(m["to"][1], f"{key}.to", f"value {window['to']!r} is out of range (allowed > from, {window['from']!r})")
    return Metric(name, column, reduce, window.get("from"), window.get("to"))


def _scenario_node(root, key):
    """The node of a dotted key in the scenario's node tree (legs by index), or a reason why not."""
    node = root
    walked = []
    for part in key.split("."):
        if isinstance(node, yaml.MappingNode):
            found = [v for k, v in node.value if isinstance(k, yaml.ScalarNode) and k.value == part]
            if not found:
                names = [k.value for k, _ in node.value if isinstance(k, yaml.ScalarNode)]
                return None, f"'{'.'.join(walked + [part])}' is not in it (keys there: {', '.join(names)})"
            node = found[0]
        elif isinstance(node, yaml.SequenceNode):
            if not part.isdigit() or int(part) >= len(node.value):
                return None, f"'{'.'.join(walked)}' is a list of {len(node.value)}: '{part}' is not an index in [0, {len(node.value) - 1}]"
            node = node.value[int(part)]
        else:
            return None, f"'{'.'.join(walked)}' is a value, it has no '{part}'"
        walked.append(part)
    if not isinstance(node, yaml.ScalarNode):
        return None, f"'{key}' is a {'list' if isinstance(node, yaml.SequenceNode) else 'section'}, not a single value"
    return node, None


def load(path):
    """The campaign of this file, validated, its points expanded (deterministic: from the seed)."""
    text, root = _compose(path, "campaign file")
    f = _File(path)
    if root is None:
        f.fail(None, "(top level)", "the file is empty")
    top = _mapping(f, root, "", ("name", "scenario", "mode", "seed", "design", "samples", "parameters", "metrics"))
    for need in ("name", "scenario", "parameters"):
        if need not in top:
            f.fail(root, need, "missing required key")
    name = _scalar(f, top["name"][1], "name")
    if not isinstance(name, str) or not NAME_RE.match(name):
        f.fail(top["name"][1], "name", f"value {top['name'][1].value!r} is not allowed "
               "(allowed: letters, digits, '.', '_', '-', starting with a letter or digit, at most 64)")
    scenario_rel = _scalar(f, top["scenario"][1], "scenario")
    if not isinstance(scenario_rel, str) or not scenario_rel:
        f.fail(top["scenario"][1], "scenario", "must be the path of the base scenario file")
    scenario_path = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(path)), scenario_rel))
    if not os.path.isfile(scenario_path):
        f.fail(top["scenario"][1], "scenario", f"base scenario {scenario_path} not found (a path relative to this file)")
    mode = _choice(f, top["mode"][1], "mode", MODES) if "mode" in top else "distributed"
    seed = _integer(f, top["seed"][1], "seed", 0, 2 ** 63 - 1) if "seed" in top else 0
    design = _choice(f, top["design"][1], "design", DESIGNS) if "design" in top else "grid"
    if design == "grid":
        if "samples" in top:
            f.fail(top["samples"][0], "samples", "applies to design random and lhs only (grid runs every combination)")
        samples = None
    else:
        if "samples" not in top:
            f.fail(top["design"][1], "samples", f"missing: design {design} needs samples (an integer in [1, {MAX_POINTS}])")
        samples = _integer(f, top["samples"][1], "samples", 1, MAX_POINTS)

    pnode = top["parameters"][1]
    entries = _mapping(f, pnode, "parameters", None)
    if not entries:
        f.fail(pnode, "parameters", "is empty (allowed: 1 or more dotted keys of the scenario)")
    parameters = [_parameter(f, f"parameters.{k}", v) for k, (_, v) in entries.items()]
    parameters = [Parameter(p.key[len("parameters."):], p.kind, p.args, p.line) for p in parameters]
    for p in parameters:
        if design == "grid" and p.kind not in ("values", "linspace"):
            f.fail(entries[p.key][1], f"parameters.{p.key}.{p.kind}",
                   "a grid takes values or linspace (uniform and normal: design random or lhs)")
    metrics = []
    if "metrics" in top:
        for mname, (k, v) in _mapping(f, top["metrics"][1], "metrics", None).items():
            metrics.append(_metric(f, mname, k, v))

    # The base scenario: each parameter must name one of its scalars.
    scenario_text, sroot = _compose(scenario_path, "base scenario")
    targets = {}
    for p in parameters:
        node, why = _scenario_node(sroot, p.key)
        if node is None:
            f.fail(entries[p.key][0], f"parameters.{p.key}",
                   f"not a scalar key of the base scenario {scenario_path}: {why}")
        targets[p.key] = (node.start_mark.index, node.end_mark.index)
    # A relative vehicle.replay is relative to the scenario file: made absolute, since the
    # point's scenario lives in the point's directory.
    extra = []
    replay, _ = _scenario_node(sroot, "vehicle.replay")
    if replay is not None and not os.path.isabs(replay.value) and "vehicle.replay" not in targets:
        absolute = os.path.join(os.path.dirname(scenario_path), replay.value)
        extra.append((replay.start_mark.index, replay.end_mark.index, json.dumps(absolute)))

    campaign = Campaign(os.path.abspath(path), text, name, scenario_path, scenario_text, mode, seed,
                        design, samples, parameters, metrics, [], targets, extra)
    campaign.points = expand(campaign, f, pnode)
    return campaign


def expand(c, f=None, node=None):
    """The points: grid in file order (the first parameter varies slowest), or samples draws
    from random.Random(seed) (Mersenne Twister: the same on every platform and Python 3)."""
    rng = random.Random(c.seed)
    if c.design == "grid":
        count = math.prod(len(p.listed) for p in c.parameters)
        if count > MAX_POINTS and f is not None:
            f.fail(node, "parameters", f"the grid has {count} points (allowed: at most {MAX_POINTS})")
        rows = list(itertools.product(*(p.listed for p in c.parameters)))
    elif c.design == "random":
        rows = [tuple(p.draw(rng.random()) for p in c.parameters) for _ in range(c.samples)]
    else:  # lhs: each parameter's [0, 1) cut into samples strata, one draw in each, strata shuffled
        n = c.samples
        columns = []
        for p in c.parameters:
            strata = list(range(n))
            rng.shuffle(strata)
            columns.append([p.draw((s + rng.random()) / n) for s in strata])
        rows = list(zip(*columns))
    width = max(4, len(str(len(rows) - 1)))
    return [Point(i, f"{i:0{width}d}", {p.key: v for p, v in zip(c.parameters, row)})
            for i, row in enumerate(rows)]
