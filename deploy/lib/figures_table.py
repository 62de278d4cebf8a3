"""Aggregates rivermap-eval JSON reports into the headline table of deploy/figures (Markdown on stdout).

Arguments: the scenario name, then PROFILE:SEED:ESTIMATE:REPORT.json per run, ESTIMATE "map" for a
rivermap-map accuracy report. For each profile, estimate and section: the median and the worst over the seeds
of the horizontal ATE RMSE and of the vertical RMSE overall; for maps, of the median distance of the map's
points to the true surfaces.
"""
import json
import statistics
import sys
from collections import defaultdict

SECTIONS = ["all", "open_sky", "short_cover", "long_cover", "monotonous_wall"]
TARGETS_M = {"all": 0.05, "open_sky": 0.05, "short_cover": 0.10, "long_cover": 0.20, "monotonous_wall": 0.05}
VERTICAL_TARGET_M = 0.10
ESTIMATES = {"adjusted": "offline (least squares)", "online": "online (on board, no corrections)"}
MAP_TARGET_M = 0.03


def main(argv):
    scenario, runs = argv[1], argv[2:]
    table = defaultdict(lambda: defaultdict(list))  # (profile, estimate) -> section -> [rmse per seed]
    maps = defaultdict(lambda: defaultdict(list))   # profile -> section -> [median distance per seed]
    seeds = defaultdict(list)
    for run in runs:
        profile, seed, estimate, path = run.split(":", 3)
        with open(path) as f:
            report = json.load(f)
        if estimate == "map":
            maps[profile]["all"].append(report["overall"]["median_m"])
            for name in SECTIONS[1:]:
                section = report["sections"].get(name)
                if section and section["points"] > 0:
                    maps[profile][name].append(section["median_m"])
            continue
        sections = report["sections"]
        for name in SECTIONS:
            section = sections.get(name)
            if section and section["ate"]["horizontal"]["count"] > 0:
                table[(profile, estimate)][name].append(section["ate"]["horizontal"]["rmse_m"])
        table[(profile, estimate)]["vertical"].append(sections["all"]["ate"]["vertical"]["rmse_m"])
        if seed not in seeds[profile]:
            seeds[profile].append(seed)
    print(f"Horizontal ATE RMSE [m] on the {scenario} survey, median / worst over world seeds; target in brackets.\n")
    header = ["profile", "trajectory", "seeds"] + [f"{s} ({TARGETS_M[s]:.2f})" for s in SECTIONS] + \
             [f"vertical ({VERTICAL_TARGET_M:.2f})"]
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for (profile, estimate), by_section in sorted(table.items()):
        cells = [profile, ESTIMATES.get(estimate, estimate), " ".join(seeds[profile])]
        for name in SECTIONS + ["vertical"]:
            values = by_section.get(name, [])
            cells.append(f"{statistics.median(values):.3f} / {max(values):.3f}" if values else "-")
        print("| " + " | ".join(cells) + " |")
    if not maps:
        return
    print(f"\nBase map from the offline trajectory: median distance of its points to the true surfaces [m], median /"
          f" worst over world seeds; target {MAP_TARGET_M:.2f} in every section.\n")
    header = ["profile", "seeds"] + SECTIONS
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for profile, by_section in sorted(maps.items()):
        cells = [profile, " ".join(seeds[profile])]
        for name in SECTIONS:
            values = by_section.get(name, [])
            cells.append(f"{statistics.median(values):.3f} / {max(values):.3f}" if values else "-")
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv)
