# Offline programs built on core alone.
