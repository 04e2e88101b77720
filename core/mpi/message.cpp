#include "core/mpi/message.h"

#include <chrono>
#include <climits>
#include <thread>

#include "core/error.h"

namespace pips::mpi {

void check(int code, const char* what) {
    if (code == MPI_SUCCESS) return;
    char text[MPI_MAX_ERROR_STRING];
    int len = 0;
    MPI_Error_string(code, text, &len);
    throw Error(std::string("MPI: ") + what + " failed: " + std::string(text, std::size_t(len)));
}

Channel::Channel(MPI_Comm of) {
    check(MPI_Comm_dup(of, &comm_), "MPI_Comm_dup");
    MPI_Comm_set_errhandler(comm_, MPI_ERRORS_RETURN);
}

Channel::~Channel() {
    if (comm_ != MPI_COMM_NULL) MPI_Comm_free(&comm_);
}

void Reader::need(std::size_t bytes) const {
    if (buf_.size() - at_ < bytes)
        throw Error("MPI: a message of " + std::to_string(buf_.size()) +
                    " bytes is shorter than its contents say");
}

void Outbox::send(MPI_Comm comm, int to, Tag tag, std::vector<char> bytes) {
    if (bytes.size() > std::size_t(INT_MAX))
        throw Error("MPI: a message of " + std::to_string(bytes.size()) +
                    " bytes is over MPI's 2 GiB count limit");
    bytes_ += bytes.size();
    Send& s = sends_.emplace_back(Send{MPI_REQUEST_NULL, std::move(bytes)});
    check(MPI_Isend(s.bytes.data(), int(s.bytes.size()), MPI_CHAR, to, tag, comm, &s.request),
          "MPI_Isend");
}

bool Outbox::progress() {
    for (auto it = sends_.begin(); it != sends_.end();) {
        int done = 0;
        check(MPI_Test(&it->request, &done, MPI_STATUS_IGNORE), "MPI_Test");
        it = done ? sends_.erase(it) : std::next(it);
    }
    return sends_.empty();
}

void Outbox::flush() {
    while (!progress()) nap();
}

bool poll(MPI_Comm comm, std::vector<char>& buf, Incoming& from) {
    int flag = 0;
    MPI_Status st;
    check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, comm, &flag, &st), "MPI_Iprobe");
    if (!flag) return false;
    int n = 0;
    MPI_Get_count(&st, MPI_CHAR, &n);
    buf.resize(std::size_t(n));
    check(MPI_Recv(buf.data(), n, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, comm, MPI_STATUS_IGNORE),
          "MPI_Recv");
    from.source = st.MPI_SOURCE;
    from.tag = st.MPI_TAG;
    return true;
}

void nap() {
    std::this_thread::sleep_for(std::chrono::microseconds(50));
}

} // namespace pips::mpi
