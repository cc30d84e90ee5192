"""The time history of a run: one row of diagnostics per recorded step,
kept in memory and written as history.csv."""
import csv
import math

COLUMNS = ("time", "step", "dt", "kinetic", "internal", "total",
           "mean_temperature", "max_speed", "min_pair_distance",
           "mean_neighbours", "wall_s")


class History:
    def __init__(self, rows=None):
        self.rows = list(rows or [])

    def record(self, diag, wall_s=0.0):
        row = {k: diag[k] for k in COLUMNS if k in diag}
        row["wall_s"] = wall_s
        if self.rows and self.rows[-1]["step"] == row["step"]:
            self.rows[-1] = row
        else:
            self.rows.append(row)

    def column(self, name):
        return [r[name] for r in self.rows]

    def until_step(self, step):
        """The rows up to and including ``step`` (for restarts)."""
        return History(r for r in self.rows if r["step"] <= step)

    def write(self, path):
        with open(path, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=COLUMNS)
            w.writeheader()
            for r in self.rows:
                w.writerow({k: r.get(k, "") for k in COLUMNS})

    @classmethod
    def read(cls, path):
        rows = []
        with open(path, newline="") as f:
            for r in csv.DictReader(f):
                row = {}
                for k, v in r.items():
                    if v in ("", None):
                        continue
                    row[k] = int(v) if k == "step" else float(v)
                rows.append(row)
        return cls(rows)

    def energy_drift(self):
        """(E_last - E_first) / |E_first| (nan without two rows)."""
        if len(self.rows) < 2:
            return math.nan
        e0, e1 = self.rows[0]["total"], self.rows[-1]["total"]
        return (e1 - e0) / abs(e0) if e0 else math.nan
