"""Shared types of the controllers: errors, footstep plans, terrain."""
