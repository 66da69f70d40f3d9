"""The central stress g_ab (T_a + T_b).e / 2 (physics §6.6 "central"; its linearisation is eq 19): no dissipation."""
from .term import Term

TERM = Term("central", stress="central", code={"force": "pfx, pfy = central_stress(g, tax, tay, tbx, tby)\n"})
