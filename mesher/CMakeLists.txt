# mesher stage library: see issue; nothing built yet.
