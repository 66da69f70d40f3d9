"""Checks: stored reference numbers (`reference`) and the paper-claims table (`claims`)."""
