"""The artificial stress: the standard force plus artificial viscosity, and with a field artificial
resistivity (physics §5.3). Its conduction is in the energy equation's term (energy.py).

v_sig is the mean of both sides' fast speeds along e (with a field) or of their fast speeds c_f.
"""
from .pressure import CS2, SOUND_SPEED2
from .term import Arg, Term, lines


def force(fx) -> str:
    if fx.magnetic:
        v_sig = """
v_sig = 0.5 * (fast_speed_along(cs2a, bax, bay, ex, ey, rhoa)
               + fast_speed_along(w[CS2_B + j], bbx, bby, ex, ey, rhob))
"""
    else:
        v_sig = "v_sig = 0.5 * (cfa + w[CF_B + j])\n"
    alpha = "alpha_ab" if fx.viscosity_switch else "alpha_v"  # the pair's coefficient (viscosity_switch.py)
    viscosity = f"""
visc = artificial_viscosity({alpha}, v_sig, vdote, rhobar, fbar)
pfx = stdx + visc * ex
pfy = stdy + visc * ey
"""
    resistivity = """
kres = artificial_resistivity(alpha_b, v_sig, rhobar, fbar)
ddx = kres * dbx
ddy = kres * dby
"""
    return lines(v_sig, viscosity, resistivity if fx.magnetic else "")


TERM = Term(
    "artificial",
    stress="artificial",
    columns=(SOUND_SPEED2,),
    inputs=(CS2,),
    partner=("CS2",),
    parameters=lambda fx: (Arg("alpha_v", "float64", lambda c: c.physics.alpha[0]),
                           *((Arg("alpha_b", "float64", lambda c: c.physics.alpha[1]),) if fx.magnetic else ())),
    code={"load": "cs2a = tab[a, CS2]\n", "force": force},
)
