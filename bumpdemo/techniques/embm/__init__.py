"""`embm`: offset (environment-mapped) bump mapping (:mod:`.technique`, :mod:`.setup`)."""
