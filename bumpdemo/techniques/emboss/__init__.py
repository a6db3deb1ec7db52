"""`emboss`: three-pass emboss bump mapping (:mod:`.technique`)."""
