"""PyBullet plant."""
