"""`dot3`: Dot3 bump mapping with emulated register combiners.

:mod:`.program` writes the per-pixel program as combiner setups per card and plans
its passes (NumPy, no GL); :mod:`.technique` compiles and draws them.
"""
