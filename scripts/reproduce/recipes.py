"""The fixed recipes of `granjam reproduce` (docs/reproduce.md): which packings each scale makes.

A recipe is data: the report prints it, and the same recipe always yields the same job list
(and, the packings being deterministic, the same files)."""

QUICK = {
    "name": "quick",
    "budget": "under 30 minutes on 2 cores (about 1e10 particle-steps)",
    "series": [
        # The mu sweep at the jamming point (pack --jamming), 3D, two initial volume fractions.
        {"dim": 3, "n": 400, "mus": ["0", "0.001", "0.01", "0.1", "0.3", "1", "inf"], "phis": ["0.40", "0.55"],
         "seeds": [1, 2], "protocol": "jamming", "options": ["--inertial-number", "1e-3"]},
        # 2D, bidisperse 1:1.4 (monodisperse disks crystallise at small mu).
        {"dim": 2, "n": 400, "mus": ["0", "0.1", "1", "inf"], "phis": ["0.70"],
         "seeds": [1, 2], "protocol": "jamming", "options": ["--inertial-number", "1e-3", "--size-ratio", "1.4"]},
    ],
    "finite_size": None,
}

PAPER = {
    "name": "paper",
    "budget": "the paper's size: N = 10,000, 20 packings per point (cluster scale; days on 2 cores)",
    "series": [
        {"dim": 3, "n": 10000, "mus": ["0", "0.001", "0.01", "0.03", "0.1", "0.3", "1", "10", "inf"],
         "phis": ["0.40", "0.55"], "seeds": list(range(1, 21)), "protocol": "jamming", "options": []},
        {"dim": 2, "n": 10000, "mus": ["0", "0.001", "0.01", "0.03", "0.1", "0.3", "1", "10", "inf"],
         "phis": ["0.70"], "seeds": list(range(1, 21)), "protocol": "jamming", "options": ["--size-ratio", "1.4"]},
        # The paper's finite-pressure packings for the large-mu end.
        {"dim": 3, "n": 10000, "mus": ["0.1", "0.3", "1", "10", "inf"], "phis": ["0.55"],
         "seeds": list(range(1, 21)), "protocol": "pressure", "pressures": ["500e3", "1500e3"], "options": []},
    ],
    # z_c and phi_c against N at the two ends of friction.
    "finite_size": {"dim": 3, "ns": [1000, 2000, 5000, 10000], "mus": ["0", "inf"], "phi": "0.55",
                    "seeds": [1, 2, 3, 4, 5], "options": []},
}

# A check of the whole pipeline in about a minute (tests/python/run_reproduce_smoke.sh): too few
# contacts for the paper's numbers, enough to exercise every step; checkpoints every half second
# so that a killed run resumes from them.
SMOKE = {
    "name": "smoke",
    "budget": "about a minute on 2 cores: a check of the pipeline, not of the physics",
    "series": [
        {"dim": 3, "n": 100, "mus": ["0", "0.3", "inf"], "phis": ["0.55"], "seeds": [1],
         "protocol": "jamming",
         "options": ["--inertial-number", "1e-3", "--ladder", "2e4", "4e4", "8e4", "--checkpoint-every", "0.5"]},
        {"dim": 2, "n": 100, "mus": ["0", "inf"], "phis": ["0.70"], "seeds": [1],
         "protocol": "jamming",
         "options": ["--inertial-number", "1e-3", "--size-ratio", "1.4", "--ladder", "2", "4", "8", "--checkpoint-every", "0.5"]},
    ],
    # The finite-size table's path too: N = 100 (shared with the series above) and 150.
    "finite_size": {"dim": 3, "ns": [100, 150], "mus": ["0"], "phi": "0.55", "seeds": [1],
                    "options": ["--inertial-number", "1e-3", "--ladder", "2e4", "4e4", "8e4", "--checkpoint-every", "0.5"]},
}

RECIPES = {"quick": QUICK, "paper": PAPER, "smoke": SMOKE}


def series_tag(series, pressure=None):
    """Name of one series' analysis: dimension, protocol and, for the jamming sweeps, phi_i."""
    if series["protocol"] == "pressure":
        return f"d{series['dim']}_p{pressure}"
    return f"d{series['dim']}"


def jobs(recipe):
    """Every packing of a recipe as a dict: tag, dim, n, mu, phi, seed, group (the analysis it feeds),
    and the pack arguments."""
    out = []

    def add(dim, n, mu, phi, seed, protocol, options, group, pressure=None):
        target = ["--jamming"] if protocol == "jamming" else ["--pressure", pressure]
        ptag = "jam" if protocol == "jamming" else f"p{pressure}"
        tag = f"d{dim}_n{n}_mu{mu}_phi{phi}_{ptag}_s{seed}"
        args = ["--dim", str(dim), "--n", str(n), "--mu", mu, "--phi-init", phi, "--seed", str(seed)]
        out.append({"tag": tag, "dim": dim, "n": n, "mu": mu, "phi": phi, "seed": seed, "protocol": protocol,
                    "pressure": pressure, "group": group, "args": args + target + list(options)})

    for s in recipe["series"]:
        for pressure in s.get("pressures", [None]):
            for phi in s["phis"]:
                group = (f"{series_tag(s, pressure)}_phi{phi}" if s["protocol"] == "jamming"
                         else series_tag(s, pressure))
                for mu in s["mus"]:
                    for seed in s["seeds"]:
                        add(s["dim"], s["n"], mu, phi, seed, s["protocol"], s["options"], group, pressure)
    fs = recipe.get("finite_size")
    if fs:
        for n in fs["ns"]:
            for mu in fs["mus"]:
                for seed in fs["seeds"]:
                    add(fs["dim"], n, mu, fs["phi"], seed, "jamming", fs["options"], f"finite_size_n{n}")
    # A packing shared by two groups (the same tag) is made once.
    seen, unique = {}, []
    for j in out:
        if j["tag"] in seen:
            seen[j["tag"]]["groups"].append(j["group"])
            continue
        j["groups"] = [j["group"]]
        seen[j["tag"]] = j
        unique.append(j)
    return unique
