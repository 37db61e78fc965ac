# firmware/: the TCU application (filled in by the firmware work; see issue 3).
