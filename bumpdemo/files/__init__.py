"""Reading and writing files safely, for every command: inputs (regular files or
stdin, bounded, never blocking), outputs (targets checked first, formats by
extension, ``-`` for stdout) and atomic writes (a name holds the old file or the
complete new one). Only the standard library, NumPy and Pillow; no GL."""
