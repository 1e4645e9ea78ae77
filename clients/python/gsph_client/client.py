"""The gsph service from Python: submit, watch with a callback, fetch, upload (docs/service.md)."""
import hashlib
import json
import os

import grpc
from google.protobuf import json_format

from gsph.v1 import gsph_pb2, gsph_pb2_grpc

_UPLOAD_CHUNK = 256 * 1024  # below the server's default 1 MiB message limit


class GsphError(Exception):
    """An RPC the server refused: `code` (a grpc.StatusCode) and the server's message, which
    names the field and the allowed range for bad input."""

    def __init__(self, code, message, rpc):
        super().__init__(f"{rpc}: {code.name}: {message}")
        self.code = code
        self.message = message
        self.rpc = rpc


class JobFailed(Exception):
    """Raised by Client.run when the job ends FAILED or CANCELLED; `job` is its final state."""

    def __init__(self, job):
        super().__init__(f"job {job.id} ended {job_state_name(job.state)}: {job.message}")
        self.job = job


def job_state_name(state):
    """'SUCCEEDED' for gsph_pb2.JOB_STATE_SUCCEEDED, and so on."""
    return gsph_pb2.JobState.Name(state).replace("JOB_STATE_", "")


_ENDED = (gsph_pb2.JOB_STATE_SUCCEEDED, gsph_pb2.JOB_STATE_FAILED, gsph_pb2.JOB_STATE_CANCELLED)


class Client:
    """One connection to a gsphd.

    address: host:port; token: the bearer token (default $GSPH_TOKEN); ca_cert: a PEM file for
    TLS (then the server's certificate must name the host); timeout: seconds for unary calls.
    """

    def __init__(self, address="127.0.0.1:50051", token=None, ca_cert=None, timeout=60.0):
        self._token = token if token is not None else os.environ.get("GSPH_TOKEN", "")
        if ca_cert:
            with open(ca_cert, "rb") as f:
                creds = grpc.ssl_channel_credentials(root_certificates=f.read())
            self._channel = grpc.secure_channel(address, creds)
        else:
            self._channel = grpc.insecure_channel(address)
        self._stub = gsph_pb2_grpc.GsphStub(self._channel)
        self._timeout = timeout

    def close(self):
        self._channel.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # --- calls -------------------------------------------------------------------------------
    def _metadata(self):
        return (("authorization", "Bearer " + self._token),) if self._token else ()

    def _unary(self, name, request):
        try:
            return getattr(self._stub, name)(request, metadata=self._metadata(), timeout=self._timeout)
        except grpc.RpcError as e:
            raise GsphError(e.code(), e.details(), name) from None

    @staticmethod
    def spec(spec):
        """A gsph_pb2.JobSpec from a JobSpec, a dict in the JSON mapping of examples/*.json, or the
        path of such a JSON file. Unknown fields are an error naming them."""
        if isinstance(spec, gsph_pb2.JobSpec):
            return spec
        if isinstance(spec, (str, os.PathLike)):
            with open(spec) as f:
                spec = json.load(f)
        return json_format.ParseDict(spec, gsph_pb2.JobSpec())

    def submit(self, spec, request_id="", strict=False, dry_run=False):
        """Creates a job (returns the gsph_pb2.Job at once). strict refuses a scheme predicted
        unstable; dry_run validates and returns the cost estimate without creating a job."""
        req = gsph_pb2.SubmitJobRequest(spec=self.spec(spec), request_id=request_id, strict=strict, dry_run=dry_run)
        return self._unary("SubmitJob", req)

    def job(self, job_id):
        return self._unary("GetJob", gsph_pb2.GetJobRequest(job_id=job_id))

    def jobs(self, states=()):
        """Every job, newest first (all pages)."""
        out, token = [], ""
        while True:
            r = self._unary("ListJobs", gsph_pb2.ListJobsRequest(page_size=1000, page_token=token, states=states))
            out.extend(r.jobs)
            token = r.next_page_token
            if not token:
                return out

    def cancel(self, job_id):
        return self._unary("CancelJob", gsph_pb2.CancelJobRequest(job_id=job_id))

    def resume(self, job_id):
        """Queues a FAILED job again from its last checkpoint (ResumeJob; docs/service.md)."""
        return self._unary("ResumeJob", gsph_pb2.ResumeJobRequest(job_id=job_id))

    def scenes(self):
        return list(self._unary("ListScenes", gsph_pb2.ListScenesRequest()).scenes)

    def watch(self, job_id, callback=None, include_fields=False, field_stride=1, field_interval_s=1.0):
        """Streams the job's events until it ends; calls callback(event) for each gsph_pb2.JobEvent
        (event.WhichOneof("event") is "job", "progress" or "fields"). Returns the final Job."""
        req = gsph_pb2.WatchJobRequest(job_id=job_id, include_fields=include_fields, field_stride=field_stride,
                                       field_interval_s=field_interval_s)
        try:
            for ev in self._stub.WatchJob(req, metadata=self._metadata()):
                if callback is not None:
                    callback(ev)
        except grpc.RpcError as e:
            raise GsphError(e.code(), e.details(), "WatchJob") from None
        job = self.job(job_id)
        if job.state not in _ENDED:
            raise GsphError(grpc.StatusCode.UNAVAILABLE, f"the watch of {job_id} ended while it is "
                            f"{job_state_name(job.state)}", "WatchJob")
        return job

    def fetch(self, job_id, dest_dir, files=()):
        """Writes the job's result files (all, or those named) into dest_dir; returns their paths.
        Each file is checked to arrive whole (offsets in order, size as announced)."""
        os.makedirs(dest_dir, exist_ok=True)
        req = gsph_pb2.FetchResultRequest(job_id=job_id, files=list(files))
        paths, out, name, expected = [], None, None, 0
        try:
            for chunk in self._stub.FetchResult(req, metadata=self._metadata()):
                if chunk.file_name != name:
                    if out is not None:
                        raise GsphError(grpc.StatusCode.DATA_LOSS, f"{name} ended before its last chunk", "FetchResult")
                    name = chunk.file_name
                    if os.path.basename(name) != name or name in ("", ".", ".."):
                        raise GsphError(grpc.StatusCode.DATA_LOSS, f"refusing the file name {name!r}", "FetchResult")
                    path = os.path.join(dest_dir, name)
                    out, expected = open(path, "wb"), 0
                if chunk.offset != expected:
                    raise GsphError(grpc.StatusCode.DATA_LOSS, f"{name}: chunk at {chunk.offset}, expected {expected}",
                                    "FetchResult")
                out.write(chunk.data)
                expected += len(chunk.data)
                if chunk.last:
                    out.close()
                    out = None
                    if expected != chunk.file_size:
                        raise GsphError(grpc.StatusCode.DATA_LOSS, f"{name}: {expected} of {chunk.file_size} bytes",
                                        "FetchResult")
                    paths.append(path)
                    name = None
        except grpc.RpcError as e:
            raise GsphError(e.code(), e.details(), "FetchResult") from None
        finally:
            if out is not None:
                out.close()
        return paths

    def run(self, spec, dest_dir, callback=None, **submit_options):
        """submit, watch, fetch: returns (final Job, result paths); JobFailed unless it succeeded."""
        job = self.submit(spec, **submit_options)
        final = self.watch(job.id, callback)
        if final.state != gsph_pb2.JOB_STATE_SUCCEEDED:
            raise JobFailed(final)
        return final, self.fetch(job.id, dest_dir)

    # --- inputs ------------------------------------------------------------------------------
    def inputs(self):
        """The caller's stored inputs with its quota (gsph_pb2.ListInputsResponse)."""
        return self._unary("ListInputs", gsph_pb2.ListInputsRequest())

    def delete_input(self, input_id):
        return self._unary("DeleteInput", gsph_pb2.DeleteInputRequest(input_id=input_id))

    def upload(self, path, name=None):
        """Stores an initial_conditions HDF5 file (docs/initial_conditions.md) on the server and
        returns its gsph_pb2.InputFile; its id goes into JobSpec.input_file. Content the caller
        stored before (same SHA-256) is not sent again."""
        with open(path, "rb") as f:
            digest = hashlib.sha256(f.read()).hexdigest()
        for stored in self.inputs().inputs:
            if stored.id == "sha256:" + digest:
                return stored
        size = os.path.getsize(path)
        meta = gsph_pb2.UploadInputMetadata(display_name=name or os.path.basename(path), total_size=size)

        def chunks():
            yield gsph_pb2.UploadInputChunk(metadata=meta)
            with open(path, "rb") as f:
                while True:
                    data = f.read(_UPLOAD_CHUNK)
                    if not data:
                        return
                    yield gsph_pb2.UploadInputChunk(data=data)

        try:
            return self._stub.UploadInput(chunks(), metadata=self._metadata(), timeout=self._timeout)
        except grpc.RpcError as e:
            raise GsphError(e.code(), e.details(), "UploadInput") from None
