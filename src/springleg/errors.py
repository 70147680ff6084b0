"""Exceptions raised for bad input."""

from __future__ import annotations


class SpringlegError(ValueError):
    """Bad input: the message names the value, what is wrong and how to fix it."""


class ConfigError(SpringlegError):
    """A configuration file or command-line value is unusable."""
