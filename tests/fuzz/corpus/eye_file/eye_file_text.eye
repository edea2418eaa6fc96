this is not an eye file
