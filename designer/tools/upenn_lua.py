"""A UPennalizers configuration file (Lua, such as ``Config_OP_Kick.lua``) evaluated in a sandbox,
its tables returned as Python data (the ``lupa`` package, Lua 5.4; the ``import`` extra).

The file runs with no file, OS or network access: no ``io``, ``os``, ``debug``, ``load``,
``dofile``, ``loadfile``, ``loadstring``, ``package`` loaders, ``coroutine``, ``pcall`` or string
patterns (``find``, ``match``, ``gmatch``, ``gsub``: unbounded in C). What such files need is
stubbed: ``module(...)`` and ``package.seeall`` (the file's globals land in its own table),
``require`` of ``vector`` (``vector.new``, element-wise ``+ - * /`` and scaling), ``Config``
(``Config.servo.pid``), ``unix.gethostname`` and ``calibration.cal`` (empty: no robot's
calibration), and the ``math`` library. A run is bounded: :data:`MAX_SOURCE_BYTES` of source,
:data:`MAX_MEMORY_BYTES` of Lua memory, :data:`MAX_INSTRUCTIONS` Lua instructions and
:data:`MAX_CPU_S` of processor time, :data:`MAX_VALUES` values returned. Anything else is a
:class:`LuaConfigError` naming the file, the line and the rule.
"""

from __future__ import annotations

import os
import re
from typing import Any

from ..errors import KickDesignerError
from ..files import FileTooLargeError, read_regular

MAX_SOURCE_BYTES = 256 * 1024
"""A configuration file's size, at most (the authors' largest is 12 KB)."""
MAX_MEMORY_BYTES = 32 * 1024 * 1024
"""The Lua heap a run may use."""
MAX_INSTRUCTIONS = 20_000_000
"""Lua instructions a run may execute (the authors' files take about 10 000)."""
MAX_CPU_S = 2.0
"""Processor time a run may take, seconds (checked with the instruction count)."""
HOOK_EVERY = 1000
"""Instructions between two checks of the bounds."""
MAX_VALUES = 100_000
"""Numbers, strings and tables that the returned tables may hold."""
MAX_DEPTH = 16
"""Nesting of the returned tables, at most."""
DEFAULT_SERVO_PID = 1
"""``Config.servo.pid`` of the stub: 1, the MX-28 firmware the authors' DARwIn-OP ran."""

LuaValue = float | int | str | bool | list[Any] | dict[str, Any]
"""A value read from the file: numbers, strings, booleans, sequences (Lua tables with keys 1..n)
as lists and other tables as dicts with string keys."""


class LuaConfigError(KickDesignerError):
    """A configuration file that cannot be evaluated: ``source``, ``line`` (or None) and the
    ``rule`` it broke."""

    def __init__(self, source: str, line: int | None, rule: str) -> None:
        self.source = source
        self.line = line
        self.rule = rule
        where = f"{source}:{line}" if line is not None else source
        super().__init__(f"{where}: {rule}")


# The sandbox, in Lua (the project's own code): returns run(source, chunkname, pid) -> env.
_PRELUDE = r"""
local real_G, sethook, getinfo, clock = _G, debug.sethook, debug.getinfo, os.clock
local load, setmetatable, getmetatable, error, pairs, type = load, setmetatable, getmetatable,
  error, pairs, type
local MAX_INSTRUCTIONS, HOOK_EVERY, MAX_CPU = ...

local function copy(lib, names)
  local t = {}
  for _, k in ipairs(names) do t[k] = lib[k] end
  return t
end

local safe_string = copy(string, {"byte", "char", "format", "len", "lower", "rep", "reverse",
  "sub", "upper"})
local safe_math = {}
for k, v in pairs(math) do safe_math[k] = v end
local safe_table = copy(table, {"concat", "insert", "remove", "sort", "unpack"})

local vmeta = {}
local function vnew(t)
  local v = {}
  if t ~= nil then
    if type(t) ~= "table" then error("vector.new expects a table, got " .. type(t), 2) end
    for i = 1, #t do v[i] = t[i] end
  end
  return setmetatable(v, vmeta)
end
local function zip(a, b, f)
  local v = {}
  if type(a) == "number" then for i = 1, #b do v[i] = f(a, b[i]) end
  elseif type(b) == "number" then for i = 1, #a do v[i] = f(a[i], b) end
  else for i = 1, #a do v[i] = f(a[i], b[i]) end end
  return setmetatable(v, vmeta)
end
vmeta.__add = function(a, b) return zip(a, b, function(x, y) return x + y end) end
vmeta.__sub = function(a, b) return zip(a, b, function(x, y) return x - y end) end
vmeta.__mul = function(a, b) return zip(a, b, function(x, y) return x * y end) end
vmeta.__div = function(a, b) return zip(a, b, function(x, y) return x / y end) end
vmeta.__unm = function(a) return zip(a, -1, function(x, y) return x * y end) end
local vector = {new = vnew, zeros = function(n)
  local v = {}
  for i = 1, n do v[i] = 0 end
  return setmetatable(v, vmeta)
end}

local function strict(t, what, known)
  return setmetatable(t, {__index = function(_, k)
    error(what .. "." .. tostring(k) .. " is not provided by the importer's stub (it provides "
      .. known .. ")", 2)
  end})
end

return function(source, chunkname, pid)
  local stubs = {
    vector = vector,
    Config = strict({servo = strict({pid = pid}, "Config.servo", "pid")}, "Config",
      "Config.servo.pid"),
    unix = {gethostname = function() return "kick-designer" end},
    calibration = {cal = {}},
  }
  local safe = {
    assert = assert, error = error, ipairs = ipairs, next = next, pairs = pairs,
    select = select, tonumber = tonumber, tostring = tostring, type = type,
    rawequal = rawequal, rawget = rawget, rawset = rawset, rawlen = rawlen,
    setmetatable = setmetatable, getmetatable = getmetatable, unpack = table.unpack,
    math = safe_math, string = safe_string, table = safe_table,
    print = function() end,
    module = function() end,
    package = {seeall = true},
  }
  for k, v in pairs(stubs) do safe[k] = v end
  safe.require = function(name)
    local stub = stubs[name]
    if stub == nil then
      error("require '" .. tostring(name) .. "': no module is loaded from disk; the importer "
        .. "stubs only vector, Config, unix and calibration", 2)
    end
    return stub
  end
  local env = setmetatable({}, {__index = safe})
  local chunk, message = load(source, chunkname, "t", env)
  if chunk == nil then return nil, "syntax", message end
  local count, start = 0, clock()
  local string_meta = getmetatable("")
  local real_index = string_meta.__index
  string_meta.__index = safe_string
  sethook(function()
    count = count + HOOK_EVERY
    if count > MAX_INSTRUCTIONS or clock() - start > MAX_CPU then
      local info = getinfo(2, "Sl")
      local where = info and info.currentline or -1
      error(string.format("@%d@ runs too long: over %d Lua instructions or %.1f s (an endless "
        .. "loop?)", where, MAX_INSTRUCTIONS, MAX_CPU), 0)
    end
  end, "", HOOK_EVERY)
  local ok, err = real_G.pcall(chunk)
  sethook()
  string_meta.__index = real_index
  if not ok then return nil, "runtime", err end
  return env
end
"""

_MEMORY_RULE = f"uses over {MAX_MEMORY_BYTES // (1024 * 1024)} MiB of Lua memory (a huge table?)"
_LINE = re.compile(r"^(?:.*?):(\d+): (.*)$", re.DOTALL)
_HOOK_LINE = re.compile(r"^@(-?\d+)@ (.*)$", re.DOTALL)
_FORBIDDEN = re.compile(
    r"(?:global|field|method) '(os|io|debug|load|loadstring|loadfile|dofile|coroutine|pcall|xpcall|"
    r"collectgarbage|find|match|gmatch|gsub|dump)'"
)


def _located(source: str, message: str) -> LuaConfigError:
    """The error of a Lua message ``chunk:LINE: text`` (or the hook's ``@LINE@ text``)."""
    line: int | None = None
    m = _HOOK_LINE.match(message) or _LINE.match(message)
    if m:
        line = int(m.group(1)) if int(m.group(1)) > 0 else None
        message = m.group(2)
    forbidden = _FORBIDDEN.search(message)
    if forbidden:
        message += (
            f" ({forbidden.group(1)!r} is not in the sandbox: no file, OS or network access,"
            " no code loading)"
        )
    return LuaConfigError(source, line, message[:300])


def evaluate_lua(
    text: str | bytes, source: str, servo_pid: int = DEFAULT_SERVO_PID
) -> dict[str, Any]:
    """The globals that configuration ``text`` (named ``source`` in messages) defines, as Python
    data (:data:`LuaValue`; functions left out), evaluated in the sandbox of this module."""
    import lupa.lua54 as lua  # the optional ``import`` extra

    raw = text.encode("utf-8") if isinstance(text, str) else text
    if len(raw) > MAX_SOURCE_BYTES:
        raise LuaConfigError(
            source, None, f"{len(raw)} bytes: a configuration file may have {MAX_SOURCE_BYTES}"
        )
    chunkname = "=" + os.path.basename(source)
    runtime = lua.LuaRuntime(
        register_eval=False,
        register_builtins=False,
        max_memory=MAX_MEMORY_BYTES,
        attribute_filter=_no_attributes,
    )
    try:
        run = runtime.execute(_PRELUDE, MAX_INSTRUCTIONS, HOOK_EVERY, MAX_CPU_S)
        env, _, message = _returned(run(raw, chunkname, servo_pid))
    except lua.LuaMemoryError:
        raise LuaConfigError(source, None, _MEMORY_RULE) from None
    except lua.LuaError as exc:
        raise _located(source, str(exc)) from None
    if env is None:
        if "not enough memory" in str(message):
            raise LuaConfigError(source, None, _MEMORY_RULE)
        raise _located(source, str(message))
    values = [0]
    return {
        str(k): _python(v, source, values, 1)
        for k, v in env.items()
        if lua.lua_type(v) != "function"
    }


def _returned(result: Any) -> tuple[Any, Any, Any]:
    """(env, kind, message) of the sandbox's answer: the env alone, or nil and the error."""
    if isinstance(result, tuple):
        padded = (*result, None, None)
        return padded[0], padded[1], padded[2]
    return result, None, None


def _no_attributes(obj: object, name: object, setting: bool) -> str:
    raise AttributeError("no Python objects are reachable from the sandbox")


def _python(value: Any, source: str, count: list[int], depth: int) -> Any:
    """A Lua value as Python data, counting values against :data:`MAX_VALUES`."""
    import lupa.lua54 as lua

    count[0] += 1
    if count[0] > MAX_VALUES:
        raise LuaConfigError(source, None, f"its tables hold over {MAX_VALUES} values")
    kind = lua.lua_type(value)
    if kind is None:  # a Python number, string or boolean
        return value.decode("utf-8", "replace") if isinstance(value, bytes) else value
    if kind != "table":
        return None
    if depth > MAX_DEPTH:
        raise LuaConfigError(source, None, f"tables nested deeper than {MAX_DEPTH} levels")
    items = [
        (k, _python(v, source, count, depth + 1))
        for k, v in value.items()
        if lua.lua_type(v) in (None, "table")
    ]
    keys = [k for k, _ in items]
    if all(type(k) is int for k in keys) and sorted(keys) == list(range(1, len(keys) + 1)):
        return [v for _, v in sorted(items, key=lambda kv: int(kv[0]))]
    return {str(k): v for k, v in items}


def read_lua(path: str | os.PathLike[str], servo_pid: int = DEFAULT_SERVO_PID) -> dict[str, Any]:
    """:func:`evaluate_lua` on the file at ``path`` (a regular file of at most
    :data:`MAX_SOURCE_BYTES`)."""
    shown = os.fspath(path)
    try:
        data = read_regular(path, limit=MAX_SOURCE_BYTES, display=shown).data
    except FileTooLargeError as exc:
        raise LuaConfigError(
            shown, None, f"{exc.size} bytes: a configuration file may have {MAX_SOURCE_BYTES}"
        ) from None
    return evaluate_lua(data, shown, servo_pid)
