// Cut graph, combing, cut chains and vertex wedges for the seamless parametrization
// (Nieser et al. 2012 §5, Bommes et al. 2009 MIQ §3). Internal to param.
#pragma once
#include <utility>
#include <vector>

#include "field/field.h"
#include "param/param.h"

namespace dupin::param_detail {

//! One maximal path of cut edges between nodes (singular, boundary or branching vertices).
//! Its left side is the side of the half-edges whose direction follows the walk; crossing from
//! left to right: uv_right = R^k uv_left + t (t = the chain's two integer unknowns).
struct Chain {
  std::vector<int> left;  //!< left half-edges in walk order
  int k = 0;              //!< rotation exponent in [0, 6)
  int v0 = -1, v1 = -1;   //!< end nodes
};

//! Affine dependence of a wedge on its vertex's base value: x = R^K x_base + Σ M·t_chain.
struct WedgeForm {
  int vertex = -1;
  int K = 0;
  std::vector<std::pair<int, Mat2i>> terms;  //!< (chain, M), sorted by chain
};

//! Closure around an interior vertex with cuts: x_base = R^K x_base + Σ M·t_chain.
struct Closure {
  int vertex = -1;
  int K = 0;
  std::vector<std::pair<int, Mat2i>> terms;
};

struct CutLayout {
  std::vector<int> branch;           //!< #F combing branch in [0, 6)
  std::vector<double> combed_angle;  //!< #F angle[f] + branch·π/3
  std::vector<int> jump;             //!< #3F combed period jump (0 on the dual tree)
  std::vector<uint8_t> is_cut;       //!< #E
  std::vector<uint8_t> singular;     //!< #V
  std::vector<int> index_sixths;     //!< #V
  std::vector<Chain> chains;
  std::vector<int> chain_of_edge;    //!< #E, −1 if not cut
  std::vector<uint8_t> is_left;      //!< #3F
  std::vector<int> edge_chain_of_halfedge;  //!< #3F chain of the half-edge's edge, −1 if uncut
  std::vector<int> corner_wedge;     //!< #3F corner (f, i) ↔ half-edge 3f+i → wedge
  std::vector<WedgeForm> wedges;
  std::vector<Closure> closures;
  std::vector<int> face_component;   //!< #F
  int num_components = 0;
  std::vector<int> root_face;        //!< per component, root of the dual tree
};

//! Rotation exponent and translation matrix S of half-edge h's transition in terms of its chain
//! unknown t: uv_twin = R^k uv + S t.
void halfedge_transition(const CutLayout& c, int h, int* k, Mat2i* S);

CutLayout compute_cut_layout(const TriMesh& m, const TriTopology& t, const FieldResult& field);

}  // namespace dupin::param_detail
