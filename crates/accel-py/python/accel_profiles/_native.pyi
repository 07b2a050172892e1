from typing import Any, Optional

__version__: str

def predict(
    table: Any,
    *,
    physics: str = "extended",
    surface: Optional[str] = None,
    threads: int = 1,
    on_error: str = "raise",
) -> Any: ...
def trajectory_ipc(
    scenario: str, *, decimals: Optional[int] = None, tables: Optional[str] = None
) -> bytes: ...
def catalogue_json(*, tables: Optional[str] = None) -> str: ...
