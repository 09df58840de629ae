// One solve over several MPI processes (dynstab/distributed/distributed.hpp).
#include "dynstab/distributed/distributed.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "dynstab/errors.hpp"
#include "dynstab/mesh_metrics.hpp"

namespace dynstab::distributed {

namespace {
constexpr int halo_layers = 2;  // the second-order residual of the own cells (mesh::MeshPart)
constexpr int state_tag = 7;
constexpr std::size_t sz(solver::index_t i) { return static_cast<std::size_t>(i); }
}  // namespace

Communicator::Communicator(MPI_Comm comm) : comm_(comm) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
}

double Communicator::min(double x) const {
  double out = x;
  MPI_Allreduce(&x, &out, 1, MPI_DOUBLE, MPI_MIN, comm_);
  return out;
}

DistributedMesh::DistributedMesh(const mesh::UnstructuredMesh& whole, const Communicator& comm) : comm_(comm) {
  const mesh::MeshFaces faces = mesh::build_faces(whole);
  const mesh::CellGraph graph = mesh::cell_graph(whole.n_cells(), faces.owner, faces.neighbour);
  const std::vector<solver::index_t> parts = mesh::partition_cells(graph, comm.size());
  part_ = mesh::extract_part(whole, faces, graph, parts, comm.rank(), halo_layers);
  fv_ = solver::build_fv_mesh(part_.mesh);
  own_.assign(sz(fv_.n_cells), 0);
  whole_cell_.resize(sz(fv_.n_cells));
  std::vector<solver::index_t> fv_of_whole(sz(whole.n_cells()), -1);
  for (solver::index_t i = 0; i < fv_.n_cells; ++i) {
    const solver::index_t local = fv_.cell_from_mesh[sz(i)];
    own_[sz(i)] = local < part_.own_cells;
    if (own_[sz(i)]) own_list_.push_back(i);
    whole_cell_[sz(i)] = part_.global_cell[sz(local)];
    fv_of_whole[sz(whole_cell_[sz(i)])] = i;
  }
  // With every other process: what it needs of ours (our cells in its halo) and what we
  // need of its (our halo cells it owns), both in whole-mesh order so that the two sides
  // of a message agree on it.
  for (int r = 0; r < comm.size(); ++r) {
    if (r == comm.rank()) continue;
    Link link;
    link.rank = r;
    for (solver::index_t g : mesh::halo_cells(graph, parts, r, halo_layers))
      if (parts[sz(g)] == comm.rank()) link.send.push_back(g);
    for (std::size_t k = sz(part_.own_cells); k < part_.global_cell.size(); ++k)
      if (parts[sz(part_.global_cell[k])] == r) link.recv.push_back(part_.global_cell[k]);
    if (link.send.empty() && link.recv.empty()) continue;
    std::sort(link.send.begin(), link.send.end());
    std::sort(link.recv.begin(), link.recv.end());
    for (auto* list : {&link.send, &link.recv})
      for (solver::index_t& g : *list) g = fv_of_whole[sz(g)];
    links_.push_back(std::move(link));
  }
}

template <class Pack, class Unpack>
void DistributedMesh::exchange_cells(std::size_t width, const Pack& pack, const Unpack& unpack) const {
  requests_.clear();
  requests_.reserve(2 * links_.size());
  for (const Link& link : links_) {
    link.recv_buffer.resize(width * link.recv.size());
    requests_.emplace_back();
    MPI_Irecv(link.recv_buffer.data(), static_cast<int>(link.recv_buffer.size()), MPI_DOUBLE, link.rank, state_tag,
              comm_.comm(), &requests_.back());
  }
  for (const Link& link : links_) {
    link.send_buffer.resize(width * link.send.size());
    for (std::size_t k = 0; k < link.send.size(); ++k) pack(link.send[k], &link.send_buffer[width * k]);
    requests_.emplace_back();
    MPI_Isend(link.send_buffer.data(), static_cast<int>(link.send_buffer.size()), MPI_DOUBLE, link.rank, state_tag,
              comm_.comm(), &requests_.back());
  }
  MPI_Waitall(static_cast<int>(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE);
  for (const Link& link : links_)
    for (std::size_t k = 0; k < link.recv.size(); ++k) unpack(link.recv[k], &link.recv_buffer[width * k]);
}

void DistributedMesh::exchange(solver::State& u) const {
  if (u.size() != fv_.n_cells)
    throw InputError("distributed: a state of " + std::to_string(u.size()) + " cells for a part of " +
                     std::to_string(fv_.n_cells));
  constexpr std::size_t nv = solver::State::n_vars;
  const auto vars = u.vars();
  exchange_cells(
      nv, [&](solver::index_t c, double* out) { for (std::size_t v = 0; v < nv; ++v) out[v] = (*vars[v])[sz(c)]; },
      [&](solver::index_t c, const double* in) { for (std::size_t v = 0; v < nv; ++v) (*vars[v])[sz(c)] = in[v]; });
}

void DistributedMesh::exchange_values(std::span<double> values, std::size_t width) const {
  if (values.size() != width * sz(fv_.n_cells))
    throw InputError("distributed: " + std::to_string(values.size()) + " values for a part of " +
                     std::to_string(fv_.n_cells) + " cells of " + std::to_string(width));
  exchange_cells(
      width, [&](solver::index_t c, double* out) { std::copy_n(&values[width * sz(c)], width, out); },
      [&](solver::index_t c, const double* in) { std::copy_n(in, width, &values[width * sz(c)]); });
}

void DistributedMesh::zero_halo(solver::State& dudt) const {
  for (auto* v : dudt.vars())
    for (solver::index_t i = 0; i < fv_.n_cells; ++i)
      if (!own_[sz(i)]) (*v)[sz(i)] = 0.0;
}

solver::Loads DistributedMesh::integrate_loads(const solver::State& u, const solver::FreeStream& fs,
                                               const solver::LoadReference& ref) const {
  solver::Loads own = solver::integrate_loads(fv_, u, fs, ref, part_.own_patch_faces);
  // Every process's patch forces and moments, then their sums in rank order.
  std::vector<double> mine;
  for (const solver::PatchLoads& p : own.patches)
    for (int k = 0; k < 3; ++k) mine.push_back(p.force[k]), mine.push_back(p.moment[k]);
  std::vector<double> all(mine.size() * static_cast<std::size_t>(comm_.size()));
  MPI_Allgather(mine.data(), static_cast<int>(mine.size()), MPI_DOUBLE, all.data(), static_cast<int>(mine.size()),
                MPI_DOUBLE, comm_.comm());
  solver::Loads out;
  out.total.family = "total";
  const double q = fs.dynamic_pressure();
  for (std::size_t p = 0; p < own.patches.size(); ++p) {
    solver::PatchLoads pl;
    pl.family = own.patches[p].family;
    for (int r = 0; r < comm_.size(); ++r) {
      const double* x = &all[static_cast<std::size_t>(r) * mine.size() + 6 * p];
      for (int k = 0; k < 3; ++k) pl.force[k] += x[2 * k], pl.moment[k] += x[2 * k + 1];
    }
    pl.coefficients = solver::load_coefficients(pl.force, pl.moment, q, ref);
    out.total.force += pl.force;
    out.total.moment += pl.moment;
    out.patches.push_back(std::move(pl));
  }
  out.total.coefficients = solver::load_coefficients(out.total.force, out.total.moment, q, ref);
  return out;
}

double DistributedMesh::dot(const solver::State& a, const solver::State& b) const {
  double mine = 0.0;
  const auto as = a.vars(), bs = b.vars();
  for (solver::index_t i : own_list_)
    for (std::size_t v = 0; v < solver::State::n_vars; ++v) mine += (*as[v])[sz(i)] * (*bs[v])[sz(i)];
  std::vector<double> all(static_cast<std::size_t>(comm_.size()));
  MPI_Allgather(&mine, 1, MPI_DOUBLE, all.data(), 1, MPI_DOUBLE, comm_.comm());
  double sum = 0.0;
  for (double x : all) sum += x;  // in rank order: the same on every process
  return sum;
}

std::array<double, 5> DistributedMesh::residual_norms(const solver::State& r) const {
  double sums[6] = {0, 0, 0, 0, 0, 0};  // Σ r² per component over the own cells, and their count
  const auto vars = r.vars();
  for (solver::index_t i = 0; i < fv_.n_cells; ++i) {
    if (!own_[sz(i)]) continue;
    for (std::size_t v = 0; v < 5; ++v) sums[v] += (*vars[v])[sz(i)] * (*vars[v])[sz(i)];
    sums[5] += 1.0;
  }
  std::vector<double> all(6 * static_cast<std::size_t>(comm_.size()));
  MPI_Allgather(sums, 6, MPI_DOUBLE, all.data(), 6, MPI_DOUBLE, comm_.comm());
  double total[6] = {0, 0, 0, 0, 0, 0};
  for (int p = 0; p < comm_.size(); ++p)  // in rank order: the same on every process
    for (std::size_t k = 0; k < 6; ++k) total[k] += all[6 * static_cast<std::size_t>(p) + k];
  std::array<double, 5> out{};
  for (std::size_t v = 0; v < 5; ++v) out[v] = std::sqrt(total[v] / std::max(total[5], 1.0));
  return out;
}

namespace {
/// FvMesh index of each whole-mesh (UnstructuredMesh) cell.
std::vector<solver::index_t> fv_of_mesh(const solver::FvMesh& fv) {
  std::vector<solver::index_t> out(sz(fv.n_cells));
  for (solver::index_t i = 0; i < fv.n_cells; ++i) out[sz(fv.cell_from_mesh[sz(i)])] = i;
  return out;
}
}  // namespace

solver::State DistributedMesh::gather(const solver::State& u, const solver::FvMesh& whole) const {
  constexpr std::size_t nv = solver::State::n_vars;
  // Each process sends (whole-mesh index, 5 values) of its own cells; rank 0 places them.
  std::vector<double> mine;
  mine.reserve((nv + 1) * own_list_.size());
  const auto vars = u.vars();
  for (solver::index_t i : own_list_) {
    mine.push_back(static_cast<double>(whole_cell_[sz(i)]));
    for (std::size_t v = 0; v < nv; ++v) mine.push_back((*vars[v])[sz(i)]);
  }
  const int count = static_cast<int>(mine.size());
  std::vector<int> counts(static_cast<std::size_t>(comm_.size())), offsets(counts.size());
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm_.comm());
  std::vector<double> all;
  if (comm_.rank() == 0) {
    int total = 0;
    for (std::size_t r = 0; r < counts.size(); ++r) offsets[r] = total, total += counts[r];
    all.resize(sz(total));
  }
  MPI_Gatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, 0, comm_.comm());
  if (comm_.rank() != 0) return {};
  if (all.size() != (nv + 1) * sz(whole.n_cells))
    throw CheckError("distributed: the processes' own cells are " + std::to_string(all.size() / (nv + 1)) +
                     ", the whole mesh has " + std::to_string(whole.n_cells));
  const std::vector<solver::index_t> fv_index = fv_of_mesh(whole);
  solver::State out(whole.n_cells);
  const auto out_vars = out.vars();
  for (std::size_t k = 0; k < all.size(); k += nv + 1) {
    const std::size_t g = sz(fv_index[static_cast<std::size_t>(all[k])]);
    for (std::size_t v = 0; v < nv; ++v) (*out_vars[v])[g] = all[k + 1 + v];
  }
  return out;
}

solver::State DistributedMesh::part_of(const solver::State& u_whole, const solver::FvMesh& whole) const {
  if (u_whole.size() != whole.n_cells)
    throw InputError("distributed: a state of " + std::to_string(u_whole.size()) + " cells for a mesh of " +
                     std::to_string(whole.n_cells));
  const std::vector<solver::index_t> fv_index = fv_of_mesh(whole);
  solver::State out(fv_.n_cells);
  const auto in = u_whole.vars();
  const auto vars = out.vars();
  for (solver::index_t i = 0; i < fv_.n_cells; ++i) {
    const std::size_t g = sz(fv_index[sz(whole_cell_[sz(i)])]);
    for (std::size_t v = 0; v < solver::State::n_vars; ++v) (*vars[v])[sz(i)] = (*in[v])[g];
  }
  return out;
}

solver::Processes DistributedMesh::process_sums(const solver::FreeStream& fs, const solver::LoadReference& ref,
                                                const solver::FvMesh* whole) const {
  solver::Processes p;
  p.exchange = [this](solver::State& u) { exchange(u); };
  p.mask = [this](solver::State& r) { zero_halo(r); };
  p.exchange_values = [this](std::span<double> x, std::size_t width) { exchange_values(x, width); };
  p.own = &own_;
  p.residual_norms = [this](const solver::State& r) { return residual_norms(r); };
  p.all = [this](bool x) {
    int mine = x ? 1 : 0, every = 0;
    MPI_Allreduce(&mine, &every, 1, MPI_INT, MPI_MIN, comm_.comm());
    return every == 1;
  };
  p.min = [this](double x) { return comm_.min(x); };
  p.dot = [this](const solver::State& a, const solver::State& b) { return dot(a, b); };
  int own = part_.own_cells, cells = 0;
  MPI_Allreduce(&own, &cells, 1, MPI_INT, MPI_SUM, comm_.comm());
  p.cells = cells;
  p.loads = [this, fs, ref](const solver::State& u) { return integrate_loads(u, fs, ref); };
  p.count = comm_.size();
  p.writer = comm_.rank() == 0;
  if (whole) {
    p.whole = whole;
    p.gather = [this, whole](const solver::State& u) { return gather(u, *whole); };
    p.part_of = [this, whole](const solver::State& u) { return part_of(u, *whole); };
  }
  return p;
}

}  // namespace dynstab::distributed
