# fuzz targets (added per parser)
