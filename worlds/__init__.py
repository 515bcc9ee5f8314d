"""World files: the schema and loader, the hotel definition, the simulated worker and assets."""
