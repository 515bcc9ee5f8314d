"""The agr command line, scenario runner, tree runtime, decision node, benchmarks, dashboard."""
