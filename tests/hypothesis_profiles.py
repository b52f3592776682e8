"""The property tests' profiles: ``default`` for `make test`, ``fast`` (a
fifth of the examples) for `make test-fast`. A test that asks for more
examples than the profile's takes :func:`examples`, so that the fast profile
shrinks it in the same proportion."""

from __future__ import annotations

from hypothesis import settings

settings.register_profile("default", deadline=None, max_examples=40, database=None, derandomize=True)
settings.register_profile("fast", parent=settings.get_profile("default"), max_examples=8)
settings.load_profile("default")


def examples(full: int) -> int:
    """``full`` examples under the default profile, the loaded profile's
    share of them otherwise (at least 4). Read at import, after pytest's
    ``--hypothesis-profile`` has loaded the profile."""
    share = settings.default.max_examples / settings.get_profile("default").max_examples
    return max(4, round(full * share))
