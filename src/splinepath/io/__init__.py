"""Input and output: scenario files in, result JSON out, the one-line summary, figures.

Computing never happens here: these read and write what the library returns. The names
below are loaded on first use (PEP 562).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_names

if TYPE_CHECKING:
    from .files import load_scenario, load_scenario_text, result_to_dict, write_json, write_result
    from .summary import plan_summary


#: public name -> the module of this package that defines it
_LAZY = {
    "load_scenario": "files", "load_scenario_text": "files", "write_json": "files",
    "result_to_dict": "files", "write_result": "files",
    "plan_summary": "summary",
}

__getattr__, __dir__ = lazy_names(__name__, globals(), _LAZY)
__all__ = [
    "load_scenario", "load_scenario_text", "plan_summary", "result_to_dict", "write_json", "write_result",
]
