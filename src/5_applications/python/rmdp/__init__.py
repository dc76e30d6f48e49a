"""rmdp: reinforcement learning over relational MDPs, with abstraction and transfer (S2L-RL).

Domains are compiled into tabular models by the C++ library, and everything here runs there: this
package is a thin binding (docs/python.md lists the whole API).
"""

from ._rmdp import *  # noqa: F401,F403 (the binding's public names are the package's)
from ._rmdp import __version__, git_commit  # noqa: F401
