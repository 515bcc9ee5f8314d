"""The agr command line, scenario runner, tree runtime, decision node, benchmarks, dashboard."""

from agr import _native
from agr.worlds import limits as _limits

# The planning core declares the range of every number it takes; the schemas of world,
# tree and scenario files check against the same table (see agr.worlds.limits).
_limits.register(_native.limits())
