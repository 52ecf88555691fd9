"""Coast-downs: from an AMB failure to rest, with the TDBs' heat, growth and life.

A coast-down (``docs/design.md#coast-downs``) runs the machine's drop in
full transient windows, advances each TDB's thermal network
(:mod:`.heat`) on the heat the window made, feeds the grown clearances
back into the contact, and where the motion is steady advances the slow
states (spin, race speeds, temperatures) on averaged rates between windows
(:mod:`.scheme`).
"""
