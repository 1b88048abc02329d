"""The in-memory I/O map: named signals, their values, delayed changes and edge listeners.

One `IOSystem` per run lives in ``task.services["io"]`` (`get_io` creates it lazily). The EIO.cfg
reader fills it with `define(name, kind, **attrs)`; RAPID signal data (signaldi, signaldo,
signalai, signalao, signalgi, signalgo) are `SignalData` objects bound to a signal name:
configured signals through `signal_object(name)`, RAPID-declared ones by AliasIO (`connect`).

Time: delayed changes (SetDO \\SDelay, the end of a PulseDO pulse) are kept in a queue with
their due time on the task clock (`clock`, normally ``task.now``) and applied by `poll()`.
Every read and write polls first, and when the task offers ``schedule(at, callback)`` (the
interpreter's Task does) `get_io` installs it as `scheduler`, so a change is applied, and its
listeners told, exactly when it falls due.

Listeners: ``subscribe(name, callback)`` calls ``callback(name, old, new, time)`` after each
change of the signal's value (both edges, AI/AO/GI/GO on any change) and returns a function
that unsubscribes. For the interpreter's interrupts a SignalData also offers
``add_watcher(callback)`` (``callback(new_value)``; the result has ``cancel()``) and its current
``value``; the Task asks `make_data(symbol)` for the data object of a configured signal.
"""

from __future__ import annotations

import heapq
import itertools
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from rapidpy.errors import RapidError

KINDS = ("DI", "DO", "AI", "AO", "GI", "GO")
TYPE_NAMES = {k: "signal" + k.lower() for k in KINDS}  # DI -> signaldi
KIND_OF_TYPE = {v: k for k, v in TYPE_NAMES.items()}

Listener = Callable[[str, float, float, float], None]


class _Watch:
    """A subscription that `cancel()` ends (the form the interrupt table expects)."""

    def __init__(self, unsubscribe: Callable[[], None]) -> None:
        self.cancel = unsubscribe


@dataclass
class SignalDef:
    """A configured I/O signal. `width` is the bit count of a group signal; AI/AO limits are
    the logical range (no limit when min_log == max_log)."""

    name: str
    kind: str
    value: float = 0.0
    unit: str | None = None
    width: int = 32
    min_log: float = 0.0
    max_log: float = 0.0
    attrs: dict[str, Any] = field(default_factory=dict)

    @property
    def is_output(self) -> bool:
        return self.kind in ("DO", "AO", "GO")


class SignalData:
    """The value of a RAPID signal variable: which configured signal it stands for."""

    __slots__ = ("type_name", "bound", "io")

    def __init__(self, type_name: str, bound: str | None = None,
                 io: IOSystem | None = None) -> None:
        self.type_name = type_name.lower()
        self.bound = bound
        self.io = io

    def _system(self) -> IOSystem:
        if self.bound is None or self.io is None:
            raise RapidError("ERR_NO_ALIASIO_DEF", "the signal variable is not connected (AliasIO)")
        return self.io

    @property
    def value(self) -> float:
        """The signal's current value (a signal read in an expression)."""
        return self._system().value(self.bound or "")

    def add_watcher(self, callback: Callable[[float], None]) -> _Watch:
        """Call `callback(new_value)` at every change; `.cancel()` the result to stop."""
        return self._system().watch(self, callback)

    @property
    def kind(self) -> str:
        return KIND_OF_TYPE.get(self.type_name, "")

    def rapid_text(self) -> str:
        return self.bound or f"<{self.type_name}: not connected>"

    def __repr__(self) -> str:
        return f"SignalData({self.type_name!r}, {self.bound!r})"


class IOSystem:
    """All signals of the controller, by case-insensitive name."""

    def __init__(self, clock: Callable[[], float] | None = None) -> None:
        self.clock = clock
        self._signals: dict[str, SignalDef] = {}
        self._objects: dict[str, SignalData] = {}
        self._listeners: dict[str, list[Listener]] = {}
        self._pending: list[tuple[float, int, str, float]] = []
        self._seq = itertools.count()
        self._cancelled: set[int] = set()
        self._by_signal: dict[str, list[int]] = {}
        self._stopped_units: set[str] = set()
        self.pulse_base: dict[str, float] = {}  # value a running PulseDO returns to
        self.scheduler: Callable[[float, Callable[[], None]], Any] | None = None
        self._on_read: dict[str, Callable[[], None]] = {}

    # ------------------------------------------------------------ configuration
    def define(self, name: str, kind: str, **attrs: Any) -> SignalDef:
        """Create (or redefine) signal `name` of `kind` DI/DO/AI/AO/GI/GO.

        Known attrs: value (initial), unit, width (group bits), min_log, max_log; the rest is
        kept in `attrs` (EIO.cfg attributes the runtime does not use).
        """
        kind = kind.upper()
        if kind not in KINDS:
            raise ValueError(f"unknown signal kind {kind!r}")
        known = {k: attrs.pop(k) for k in ("value", "unit", "width", "min_log", "max_log")
                 if k in attrs}
        sig = SignalDef(name, kind, attrs=attrs, **known)
        sig.value = float(sig.value)
        self._signals[name.lower()] = sig
        return sig

    def signal(self, name: str) -> SignalDef | None:
        return self._signals.get(name.lower())

    def names(self) -> list[str]:
        return [s.name for s in self._signals.values()]

    def signal_object(self, name: str) -> SignalData:
        """The RAPID data object of configured signal `name` (what a program's `do1` is)."""
        sig = self._signals.get(name.lower())
        if sig is None:
            raise KeyError(name)
        obj = self._objects.get(name.lower())
        if obj is None:
            obj = self._objects[name.lower()] = SignalData(TYPE_NAMES[sig.kind], sig.name, self)
        return obj

    def make_data(self, symbol: Any) -> SignalData | None:
        """The data object for a program symbol that names a configured signal of its type
        (the Task calls this for data declared without a value), else None."""
        name = getattr(symbol, "name", None)
        rtype = getattr(symbol, "type", None)
        key = rtype.base().key if rtype is not None else ""
        sig = self._signals.get(name.lower()) if isinstance(name, str) else None
        if sig is None or key != TYPE_NAMES[sig.kind] or getattr(symbol, "dims", None):
            return None
        return self.signal_object(sig.name)

    def is_config_object(self, obj: SignalData) -> bool:
        """Is `obj` the data object of a configured signal (not an AliasIO'd variable)?"""
        return obj.bound is not None and self._objects.get(obj.bound.lower()) is obj

    def connect(self, obj: SignalData, name: str) -> None:
        """AliasIO: bind the RAPID signal variable `obj` to configured signal `name`."""
        sig = self._signals.get(name.lower())
        if sig is None:
            raise RapidError("ERR_ALIASIO_DEF", f"signal {name!r} is not in the I/O configuration")
        if obj.type_name != TYPE_NAMES[sig.kind]:
            raise RapidError("ERR_ALIASIO_TYPE", f"{name} is a {TYPE_NAMES[sig.kind]}, "
                             f"the variable a {obj.type_name}")
        obj.bound = sig.name
        obj.io = self

    def set_unit_running(self, unit: str, running: bool) -> None:
        """Simulate an I/O unit that stops answering (ERR_NORUNUNIT on access)."""
        (self._stopped_units.discard if running else self._stopped_units.add)(unit.lower())

    # ------------------------------------------------------------ access
    def resolve(self, obj: SignalData | str) -> SignalDef:
        """The signal `obj` stands for; ERR_NO_ALIASIO_DEF when it is not connected."""
        name = obj if isinstance(obj, str) else obj.bound
        if name is None:
            raise RapidError("ERR_NO_ALIASIO_DEF", "the signal variable is not connected (AliasIO)")
        sig = self._signals.get(name.lower())
        if sig is None:
            raise RapidError("ERR_NAME_INVALID", f"signal {name!r} is not in the I/O configuration")
        if sig.unit is not None and sig.unit.lower() in self._stopped_units:
            raise RapidError("ERR_NORUNUNIT", f"no contact with I/O unit {sig.unit}")
        return sig

    def now(self) -> float:
        return float(self.clock()) if self.clock is not None else 0.0

    def value(self, name: str) -> float:
        """Current value of signal `name` (after applying changes that fell due)."""
        self.poll()
        refresh = self._on_read.get(name.lower()) if self._on_read else None
        if refresh is not None:
            refresh()
        return self.resolve(name).value

    def on_read(self, name: str, refresh: Callable[[], None]) -> None:
        """Call `refresh()` before every read of signal `name` (a system output the motion
        drives: the robot is brought up to the reading instant first)."""
        self._on_read[name.lower()] = refresh

    def write(self, name: str, value: float) -> None:
        """Program write to an output: cancels that signal's pending delayed changes."""
        self.poll()
        sig = self.resolve(name)
        if not sig.is_output:
            raise RapidError("ERR_SIG_NOT_VALID", f"{sig.name} is an input signal")
        self.cancel_pending(sig.name)
        self.pulse_base.pop(sig.name.lower(), None)
        self._change(sig, value, self.now())

    def set_input(self, name: str, value: float) -> None:
        """The process / simulation drives an input (or any signal) to `value` now."""
        self.poll()
        self._change(self.resolve(name), value, self.now())

    def drive(self, name: str, value: float, at: float | None = None) -> None:
        """The I/O system itself sets signal `name` (a cross-connection result, a scripted
        input): no poll, no input/output or unit check; listeners are told the time `at`."""
        sig = self._signals.get(name.lower())
        if sig is None:
            raise KeyError(name)
        self._change(sig, value, self.now() if at is None else at)

    def schedule(self, delay: float, name: str, value: float) -> None:
        """Set output `name` to `value` `delay` seconds from now."""
        sig = self.resolve(name)
        seq = next(self._seq)
        # on the controller's microsecond clock: a num delay (1.2 stored as 1.2000000477)
        # must fall due at the tick the task wakes up at, not just after it
        due = round((self.now() + max(0.0, delay)) * 1e6) / 1e6
        heapq.heappush(self._pending, (due, seq, sig.name, float(value)))
        self._by_signal.setdefault(sig.name.lower(), []).append(seq)
        if self.scheduler is not None:
            self.scheduler(due, self.poll)

    def cancel_pending(self, name: str) -> None:
        self._cancelled.update(self._by_signal.pop(name.lower(), []))

    def has_pending(self, name: str) -> bool:
        return bool(self._by_signal.get(name.lower()))

    def next_due(self) -> float | None:
        """Time of the next delayed change, for a task that wants to wake up then."""
        while self._pending and self._pending[0][1] in self._cancelled:
            self._cancelled.discard(heapq.heappop(self._pending)[1])
        return self._pending[0][0] if self._pending else None

    def poll(self, now: float | None = None) -> None:
        """Apply every delayed change due at `now` (default: the clock), in time order."""
        t = self.now() if now is None else now
        while self._pending and self._pending[0][0] <= t:
            due, seq, name, value = heapq.heappop(self._pending)
            if seq in self._cancelled:
                self._cancelled.discard(seq)
                continue
            seqs = self._by_signal.get(name.lower(), [])
            if seq in seqs:
                seqs.remove(seq)
            if not seqs:
                self._by_signal.pop(name.lower(), None)
                self.pulse_base.pop(name.lower(), None)
            sig = self._signals.get(name.lower())
            if sig is not None:
                self._change(sig, value, due)

    # ------------------------------------------------------------ listeners
    def subscribe(self, name: str, callback: Listener) -> Callable[[], None]:
        """Call `callback(name, old, new, time)` on every change of signal `name`."""
        key = name.lower()
        self._listeners.setdefault(key, []).append(callback)

        def unsubscribe() -> None:
            cbs = self._listeners.get(key, [])
            if callback in cbs:
                cbs.remove(callback)

        return unsubscribe

    def watch(self, signal: SignalData | str, callback: Callable[[float], None]) -> _Watch:
        """Call `callback(new_value)` at every change of the signal (interrupt watchers)."""
        name = self.resolve(signal).name
        return _Watch(self.subscribe(name, lambda _n, _old, new, _t: callback(new)))

    def _change(self, sig: SignalDef, value: float, at: float) -> None:
        old, sig.value = sig.value, float(value)
        if old != sig.value:
            for cb in list(self._listeners.get(sig.name.lower(), ())):
                cb(sig.name, old, sig.value, at)


def get_io(task: Any) -> IOSystem:
    """The task's IOSystem (``task.services["io"]``), created on first use."""
    services = task.services
    io = services.get("io")
    if io is None:
        io = services["io"] = IOSystem(clock=getattr(task, "now", None))
    elif io.clock is None and hasattr(task, "now"):
        io.clock = task.now
    if io.scheduler is None and callable(getattr(task, "schedule", None)):
        io.scheduler = task.schedule
    return io
