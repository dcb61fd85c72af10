"""The held-out comparison the what-if scripts share (tools/readiness_gate.sh,
tools/probe_expansion.sh, tools/closing_gate.sh): one lattice run's `analyze` record against the
simulator run's, and over the held-out runs the occurrence, the RMS relative errors of the mean
period and the CV, and the slope of lattice against simulator period (all of them, and the
regular ones, simulator CV < 1).  A module, imported by those scripts; it prints nothing."""
import math


def errors(lattice, sim):
    """(lattice period, lattice CV, simulator period, simulator CV, period error, CV error) of two
    analysis records; the errors None unless both burst (a mean period exists: >= 3 bursts)."""
    lp, lc, sp, sc = lattice.get("mean_period"), lattice.get("cv"), sim.get("mean_period"), sim.get("cv")
    if lp is None or sp is None:
        return lp, lc, sp, sc, None, None
    return lp, lc, sp, sc, (lp - sp) / sp, (lc - sc) / sc


def rms(v):
    return math.sqrt(sum(x * x for x in v) / len(v)) if v else float("nan")


def slope(x, y):
    mx, my = sum(x) / len(x), sum(y) / len(y)
    return sum((a - mx) * (b - my) for a, b in zip(x, y)) / sum((a - mx) ** 2 for a in x)


class HeldOut:
    """The held-out runs' errors, added one run at a time."""

    def __init__(self):
        self.held, self.regular, self.occurrence, self.total = [], [], 0, 0

    def add(self, lp, lc, sp, sc, e1, e2):
        self.total += 1
        self.occurrence += (lp is None) == (sp is None)
        if e1 is not None:
            self.held.append((e1, e2, sp, lp))
            if sc < 1:
                self.regular.append((e1, e2, sp, lp))

    def stats(self):
        """[(runs, period RMS, CV RMS, slope)] for the held-out runs that burst, then the regular ones."""
        return [(len(v), rms([a[0] for a in v]), rms([a[1] for a in v]), slope([a[2] for a in v], [a[3] for a in v]))
                for v in (self.held, self.regular)]
