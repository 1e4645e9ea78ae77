"""gsph_client: a Python client of the gsph service (gRPC package gsph.v1, docs/service.md).

    from gsph_client import Client
    c = Client("127.0.0.1:50051", token="...")
    job = c.submit({"scene": "sound_wave", "tEnd": 0.5})
    final = c.watch(job.id, callback=lambda ev: print(ev))
    paths = c.fetch(job.id, "results/")

The gsph.v1 message and stub modules are generated from proto/ when gsph is built
(build/release/clients/python holds both them and this package: put it on PYTHONPATH).
"""
from .client import Client, GsphError, JobFailed, job_state_name

__all__ = ["Client", "GsphError", "JobFailed", "job_state_name"]
