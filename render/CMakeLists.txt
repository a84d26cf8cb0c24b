# Off-screen OSMesa renderer (issue 4).
