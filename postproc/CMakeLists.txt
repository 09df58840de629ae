# postproc stage library: see issue; nothing built yet.
