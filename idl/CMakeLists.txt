# Generated IDL code lives in its own target (added by the co-simulation work).
