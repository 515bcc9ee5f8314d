"""Cameras, detectors, detections to POMDP observations, data generation and training."""
