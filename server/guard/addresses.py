"""The addresses a designer is reached at: what to print, and which ``Host`` names to accept.

A server bound to a loopback address is reached as ``127.0.0.1``, ``localhost`` or ``::1``; one
bound to a wildcard (``0.0.0.0``, ``::``) at every address of this machine and its host names;
one bound to a single address at that address (and this machine's names). Anything else in a
request's ``Host`` header is a foreign name pointing at this machine (DNS rebinding) and is
refused by the servers.
"""

from __future__ import annotations

import contextlib
import ipaddress
import re
import socket
import struct
import sys

LOOPBACK_NAMES = ("127.0.0.1", "localhost", "::1")
TOKEN_PATTERN = re.compile(r"[A-Za-z0-9._~-]{1,256}")
"""Characters an access token may hold (those of ``secrets.token_urlsafe``): it travels in the
printed URLs (``?token=``) and a cookie unescaped."""
TOKEN_RULE = "1-256 letters, digits or '._~-' (as secrets.token_urlsafe makes)"
WILDCARDS = ("0.0.0.0", "::", "")


def token_problem(token: str) -> str | None:
    """Why ``token`` cannot be an access token (it breaks :data:`TOKEN_RULE`), or None."""
    if TOKEN_PATTERN.fullmatch(token) is None:
        return f"{token[:40]!r}: must be {TOKEN_RULE}"
    return None


def is_wildcard(host: str) -> bool:
    """True for an address that binds every interface."""
    return host in WILDCARDS


def is_loopback(host: str) -> bool:
    """True for ``localhost`` and loopback addresses (reachable from this machine only)."""
    if host.lower() == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


def _interface_ipv4() -> list[str]:
    """IPv4 addresses of this machine's interfaces (Linux: SIOCGIFADDR; elsewhere empty)."""
    if not sys.platform.startswith("linux"):
        return []
    import fcntl

    out: list[str] = []
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        for _, name in socket.if_nameindex():
            request = struct.pack("256s", name.encode()[:15])
            with contextlib.suppress(OSError):
                reply = fcntl.ioctl(s.fileno(), 0x8915, request)  # SIOCGIFADDR
                out.append(socket.inet_ntoa(reply[20:24]))
    return out


def _resolved(name: str) -> list[str]:
    with contextlib.suppress(OSError):
        return sorted({str(info[4][0]) for info in socket.getaddrinfo(name, None)})
    return []


def local_addresses() -> list[str]:
    """This machine's IP addresses (interfaces and what its host name resolves to), loopback
    ones last."""
    found = [*_interface_ipv4(), *_resolved(socket.gethostname())]
    unique = list(dict.fromkeys(a.split("%")[0] for a in found))
    return sorted(unique, key=lambda a: (is_loopback(a), ":" in a, a))


def machine_names() -> list[str]:
    """This machine's host names (short, fully qualified, mDNS ``.local``), lower-case."""
    short = socket.gethostname().lower()
    names = [short, socket.getfqdn().lower(), f"{short.split('.')[0]}.local"]
    return [n for n in dict.fromkeys(names) if n]


def display_addresses(host: str) -> list[str]:
    """The addresses to print for a server bound to ``host``: for a wildcard, every
    non-loopback address of this machine, then 127.0.0.1."""
    if not is_wildcard(host):
        return [host]
    others = [a for a in local_addresses() if not is_loopback(a)]
    return [*others, "127.0.0.1"]


def accepted_hosts(host: str) -> frozenset[str]:
    """Host names (lower-case, IPv6 without brackets, no port) a request may name for a server
    bound to ``host``."""
    if is_loopback(host):
        return frozenset({*LOOPBACK_NAMES, host.lower().strip("[]")})
    names = set(machine_names())
    if is_wildcard(host):
        names.update(LOOPBACK_NAMES)
        names.update(local_addresses())
    else:
        names.add(host.lower().strip("[]"))
    return frozenset(names)


def url(host: str, port: int, path: str = "/") -> str:
    """``http://host:port/path`` with IPv6 addresses bracketed."""
    shown = f"[{host}]" if ":" in host else host
    return f"http://{shown}:{port}{path}"
