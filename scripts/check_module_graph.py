#!/usr/bin/env python3
"""Checks the module graph docs/architecture.md states against the tree, both ways:

1. the graph in the doc's ```graph block (one "library: its direct dependencies" a line)
   is the one the libraries' CMakeLists.txt declare (drillkit_add_library ... DEPENDS);
2. every #include "folder/..." in a library's sources names itself or a library it depends
   on, directly or not (so no include climbs back up the graph), and the graph has no cycle.

Usage: check_module_graph.py SOURCE_DIR. Exits 1 naming each disagreement."""
import pathlib
import re
import sys

LIBRARIES = ("core", "filters", "acquisition", "model", "sim", "control", "fitting",
             "regression", "identification", "validation", "pipeline", "store")


def declared(root):
    graph = {}
    for library in LIBRARIES:
        text = (root / library / "CMakeLists.txt").read_text()
        block = text[text.index("drillkit_add_library"):]
        block = block[:block.index(")")]
        depends = block.split("DEPENDS", 1)[1] if "DEPENDS" in block else ""
        graph[library] = sorted(set(re.findall(r"drillkit::(\w+)", depends)))
    return graph


def documented(root):
    doc = (root / "docs" / "architecture.md").read_text()
    block = re.search(r"```graph\n(.*?)```", doc, flags=re.S).group(1)
    graph = {}
    for line in block.strip().splitlines():
        library, _, depends = line.partition(":")
        graph[library.strip()] = sorted(depends.split())
    return graph


def closure(graph, library, seen=None):
    seen = set() if seen is None else seen
    for dependency in graph[library]:
        if dependency not in seen:
            seen.add(dependency)
            closure(graph, dependency, seen)
    return seen


def main():
    root = pathlib.Path(sys.argv[1])
    problems = []
    graph = declared(root)
    doc = documented(root)
    if doc != graph:
        for library in sorted(set(graph) | set(doc)):
            if doc.get(library) != graph.get(library):
                problems.append(f"docs/architecture.md says {library}: {doc.get(library)}, "
                                f"{library}/CMakeLists.txt says {graph.get(library)}")
    for library in LIBRARIES:
        reach = closure(graph, library)
        if library in reach:
            problems.append(f"{library} depends on itself through {sorted(reach)}")
        for source in sorted((root / library).glob("*.[ch]*")):
            for number, line in enumerate(source.read_text().splitlines(), 1):
                match = re.match(r'#include "(\w+)/', line)
                if not match or match.group(1) not in LIBRARIES:
                    continue
                target = match.group(1)
                if target != library and target not in reach:
                    problems.append(f"{source.relative_to(root)}:{number} includes {target}/, "
                                    f"which {library} does not depend on")
    for problem in problems:
        print(problem)
    print(f"module graph: {len(LIBRARIES)} libraries, "
          f"{sum(len(d) for d in graph.values())} edges, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
