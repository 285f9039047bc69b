"""The LSTM's training step in PyTorch, the peer of `lstm_speed.rs`: the
same cell (peephole or plain, gate order i, f, g, o, a tanh output layer),
weights, batch, loss (per step the mean squared error over the batch and the
outputs, summed over the steps), gradient clipping (global norm 10) and Adam.
Reads the job as JSON on stdin; prints the loss before the first update and
the seconds per step, for a loop over time steps written with torch's ops
and, for the plain cell, for torch.nn.LSTM (its fused implementation)."""

import json
import sys
import time

import torch


def tensor(x):
    return torch.tensor(x, dtype=torch.float32)


def run(job, threads, fused):
    torch.set_num_threads(threads)
    m = job["model"]
    steps, batch = job["steps"], job["batch"]
    i_n, h_n, o_n = m["input_size"], m["hidden_size"], m["output_size"]
    x = tensor(job["inputs"]).reshape(steps, batch, i_n)
    y = tensor(job["targets"]).reshape(steps, batch, o_n)
    peephole = m["cell"] == "peephole"
    w_out = tensor(m["w_out"]).requires_grad_()
    b_out = tensor(m["b_out"]).requires_grad_()
    if fused:
        lstm = torch.nn.LSTM(i_n, h_n)
        with torch.no_grad():
            lstm.weight_ih_l0.copy_(tensor(m["w_ih"]))
            lstm.weight_hh_l0.copy_(tensor(m["w_hh"]))
            lstm.bias_ih_l0.copy_(tensor(m["b"]))
            lstm.bias_hh_l0.zero_()
        params = list(lstm.parameters()) + [w_out, b_out]

        def loss_fn():
            h, _ = lstm(x)
            out = torch.tanh(h @ w_out.T + b_out)
            return ((out - y) ** 2).mean(dim=(1, 2)).sum()
    else:
        w_ih = tensor(m["w_ih"]).requires_grad_()
        w_hh = tensor(m["w_hh"]).requires_grad_()
        b = tensor(m["b"]).requires_grad_()
        params = [w_ih, w_hh, b, w_out, b_out]
        if peephole:
            p_i, p_f, p_o = (tensor(m[k]).requires_grad_() for k in ("p_i", "p_f", "p_o"))
            params += [p_i, p_f, p_o]

        def loss_fn():
            h = torch.zeros(batch, h_n)
            c = torch.zeros(batch, h_n)
            loss = 0.0
            for t in range(steps):
                g = x[t] @ w_ih.T + h @ w_hh.T + b
                gi, gf, gg, go = g.split(h_n, dim=1)
                if peephole:
                    i = torch.sigmoid(gi + p_i * c)
                    f = torch.sigmoid(gf + p_f * c)
                else:
                    i, f = torch.sigmoid(gi), torch.sigmoid(gf)
                c = f * c + i * torch.tanh(gg)
                o = torch.sigmoid(go + p_o * c) if peephole else torch.sigmoid(go)
                h = o * torch.tanh(c)
                out = torch.tanh(h @ w_out.T + b_out)
                loss = loss + ((out - y[t]) ** 2).mean()
            return loss

    opt = torch.optim.Adam(params, lr=job["lr"], betas=(job["beta1"], 0.999), eps=1e-8)

    def step():
        opt.zero_grad()
        loss = loss_fn()
        loss.backward()
        torch.nn.utils.clip_grad_norm_(params, 10.0)
        opt.step()
        return float(loss)

    first = step()
    times = []
    for _ in range(job["repeats"]):
        start = time.perf_counter()
        step()
        times.append(time.perf_counter() - start)
    return {"loss_step1": first, "seconds_per_step": min(times)}


def main():
    job = json.load(sys.stdin)
    out = {"torch": torch.__version__, "threads": torch.get_num_threads()}
    out["loop_1_thread"] = run(job, 1, fused=False)
    out["loop_all_threads"] = run(job, job["threads"], fused=False)
    if job["model"]["cell"] == "plain":
        out["fused_1_thread"] = run(job, 1, fused=True)
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
